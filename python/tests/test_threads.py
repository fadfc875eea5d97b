"""One Engine shared by many threads: the same answers, and the GIL released while grounding."""

import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import beliefnav

PHRASES = [
    "the meeting room near the north exit",
    "room 124",
    "the lobby",
    "the kitchen",
    "the restroom nearest to the lobby",
]


def test_threads_get_identical_answers(engine):
    expected = {p: engine.ground(p) for p in PHRASES}
    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda i: (PHRASES[i % len(PHRASES)], engine.ground(PHRASES[i % len(PHRASES)])), range(80)))
    for phrase, g in results:
        assert g == expected[phrase]
    assert expected[PHRASES[0]]["goal"]["id"] == "124"


def test_reload_while_grounding(rules, office):
    e = beliefnav.Engine(rules, office, embedder="lexical")
    expected = e.ground(PHRASES[0])
    stop = threading.Event()
    errors = []

    def reloader():
        while not stop.is_set():
            try:
                e.reload()
            except Exception as err:  # pragma: no cover - would fail the test below
                errors.append(err)

    t = threading.Thread(target=reloader)
    t.start()
    try:
        with ThreadPoolExecutor(max_workers=4) as pool:
            for g in pool.map(lambda _: e.ground(PHRASES[0]), range(40)):
                assert g == expected
    finally:
        stop.set()
        t.join()
    assert errors == []


def test_gil_is_released_while_grounding(engine):
    """A pure-Python thread runs while the main thread does nothing but ground.

    With a switch interval of 10 s the interpreter never takes the GIL from the main thread by
    itself, so the ticker only gets to count when `ground` releases the GIL.
    """
    ticks = 0
    stop = threading.Event()

    def ticker():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0)

    interval = sys.getswitchinterval()
    t = threading.Thread(target=ticker)
    t.start()
    try:
        time.sleep(0.05)
        sys.setswitchinterval(10.0)
        before = ticks
        for _ in range(20):
            engine.ground("the meeting room near the north exit")
        during = ticks - before
    finally:
        sys.setswitchinterval(interval)
        stop.set()
        t.join()
    # (holding the GIL, e.g. 20 pure-Python loops, lets it count about once; grounding, hundreds)
    assert during >= 20, during
