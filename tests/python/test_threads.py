"""Long calls release the GIL: another Python thread makes progress while one thread is inside a
long epsilon call, and two threads' calls overlap in time. No wall-clock speed assertion (the
machine is shared): the evidence is that Python code ran while the C++ call was in progress, which
is impossible if the call held the GIL."""

import threading
import time

import numpy as np

from graspq import quality


def long_grasp():
    """An exact-cone GWS_F of 24 contacts: hundreds of ms of C++ (many support queries)."""
    rng = np.random.default_rng(11)
    p = rng.normal(size=(24, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p, -p


def long_call():
    p, n = long_grasp()
    return quality.epsilon(p, n, friction=0.3, cone="exact", space="F", relative_tolerance=1e-9)


def test_other_python_thread_runs_during_a_long_call():
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.0005)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        time.sleep(0.01)
        t0 = time.perf_counter()
        r = long_call()
        t1 = time.perf_counter()
    finally:
        stop.set()
        t.join()
    assert r.force_closure
    lo, hi = t0 + 0.25 * (t1 - t0), t1 - 0.25 * (t1 - t0)
    inside = [x for x in ticks if lo < x < hi]
    # Holding the GIL, the ticker could not append anything in the middle half of the call.
    assert len(inside) >= 3, f"call {t1 - t0:.3f} s, {len(inside)} ticks in its middle half"


def test_two_scoring_threads_overlap():
    spans = [None, None]
    results = [None, None]

    def work(i):
        a = time.perf_counter()
        results[i] = long_call()
        spans[i] = (a, time.perf_counter())

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0].value == results[1].value  # deterministic, no shared state
    (a0, b0), (a1, b1) = spans
    overlap = min(b0, b1) - max(a0, a1)
    # Serialised by a GIL, the two calls could overlap only by the Python glue around them.
    assert overlap > 0.5 * min(b0 - a0, b1 - a1)
