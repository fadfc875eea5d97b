//! The office phrases shared by the criterion benches and the `scale` example: one per update
//! type on maps/office.ron, a five-step chain and a typo.

pub const OFFICE: &[(&str, &str)] = &[
    ("precise", "the golden gate meeting room"),
    ("proximity", "the meeting room near the north exit"),
    (
        "directional",
        "the meeting room to the north of the entertainment area",
    ),
    ("between", "the area between yosemite and hardware"),
    ("across", "the meeting room across from the game room"),
    (
        "5-step",
        "the phone room near the kitchen and south of zion",
    ),
    ("typo", "the meeting room near the nort exit"),
];
