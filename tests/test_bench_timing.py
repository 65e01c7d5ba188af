"""bench/c_kernels.py's timing method: the driver's output read back, the statistics on synthetic
samples (the median, the rounds a slow machine ran left out, the spread), and the C timing core
itself (every cell timed once per round, a group's order rotated round by round, the clock the
thread's CPU time). No speed is asserted."""
from __future__ import annotations

import shutil
import subprocess

import pytest

from bench import c_kernels
from bench.c_kernels import (STEADY, TIMING_C, largest_spread, medians, noise, spread, spread_sentence, steady,
                              steady_rounds, timed_samples)


def test_timed_samples_reads_the_time_lines_in_order():
    text = ("out se3_act sg_d 1 2 3\n"
            "time se3_act sg_d 0 10.5\n"
            "time se3_act cas_d 0 20.25\n"
            "noise\n\n"
            "time se3_act cas_d 1 19.75\n"
            "time se3_act sg_d 1 11.5\n"
            "time so3_exp sg_d 0 3\n")
    got = timed_samples(text)
    assert got == {("se3_act", "sg_d"): [10.5, 11.5], ("se3_act", "cas_d"): [20.25, 19.75],
                   ("so3_exp", "sg_d"): [3.0]}
    assert medians(got) == {"se3_act": {"sg_d": 11.0, "cas_d": 20.0}, "so3_exp": {"sg_d": 3.0}}


def test_the_median_ignores_runs_a_busy_machine_slowed():
    quiet = [100.0 + 0.1 * (i % 7) for i in range(101)]
    busy = list(quiet)
    for i in range(0, 101, 5):  # every fifth run hit by a context switch: 3x to 10x slower
        busy[i] = quiet[i] * (3 + i % 8)
    q, b = medians({("k", "v"): quiet})["k"]["v"], medians({("k", "v"): busy})["k"]["v"]
    assert abs(b - q) / q < 0.002
    mean = sum(busy) / len(busy)
    assert mean > 1.5 * q  # what a mean (or one long run) would report


def test_spread_is_the_interquartile_range_over_the_median():
    assert spread([1.0, 2.0, 3.0, 4.0, 5.0]) == pytest.approx(2.0 / 3.0)
    assert spread([7.0] * 9) == 0.0
    assert spread([4.0]) == 0.0
    # outliers beyond the quartiles do not widen it
    assert spread([10.0] * 8 + [1000.0, 2000.0]) == 0.0


def test_largest_spread_names_the_noisiest_variant():
    samples = {("a", "sg_d"): [10.0, 10.0, 10.0, 10.0], ("a", "pin_d"): [10.0, 12.0, 14.0, 16.0],
               ("b", "sg_d"): [5.0, 5.5, 5.0, 5.5]}
    s, worst = largest_spread(samples)
    assert worst == ("a", "pin_d")
    assert s == pytest.approx(spread(samples[("a", "pin_d")]))
    assert largest_spread({}) == (0.0, None)
    assert noise(samples) == f"4 of 4 rounds kept, interquartile range ≤ {s:.0%} of the median (a pin_d)"
    assert spread_sentence(samples).startswith(f" Timing: {noise(samples)} (a round is left out")
    assert noise({}) == spread_sentence({}) == ""


def _rounds(n=100, seed=3):
    """Three variants' runs over n rounds of a steady machine: 1 % jitter around 100, 250, 2000 ns."""
    import random
    rng = random.Random(seed)
    return {("k", v): [base * (1 + 0.01 * rng.random()) for _ in range(n)]
            for v, base in (("sg_d", 100.0), ("cas_d", 250.0), ("pin_d", 2000.0))}


def test_a_steady_machine_keeps_every_round():
    samples = _rounds()
    assert steady_rounds(samples) == list(range(100))
    assert steady(samples) == samples


def test_rounds_of_a_slow_spell_are_left_out_even_when_most_are_slow():
    quiet = _rounds()
    m = medians(quiet)["k"]
    spell = range(30, 95)  # 65 of 100 rounds: the machine slowed every variant, the fast code most
    slow = {k: [x * ((1.9 if k[1] != "pin_d" else 1.3) if r in spell else 1.0) for r, x in enumerate(xs)]
            for k, xs in quiet.items()}
    assert steady_rounds(slow) == [r for r in range(100) if r not in spell]
    got = medians(slow)["k"]
    for v in m:
        assert got[v] == pytest.approx(m[v], rel=0.01)
    # the plain median of every round would move the ratio Pinocchio / sg by a third
    import statistics
    plain = {v: statistics.median(slow[("k", v)]) for v in m}
    assert plain["pin_d"] / plain["sg_d"] < 0.75 * m["pin_d"] / m["sg_d"]


def test_a_burst_is_left_out_and_a_round_near_the_pace_is_kept():
    samples = _rounds()
    burst = {k: [x * (1.6 if r in (7, 8, 60) else STEADY - 0.05 if r == 9 else 1.0) for r, x in enumerate(xs)]
             for k, xs in samples.items()}
    assert steady_rounds(burst) == [r for r in range(100) if r not in (7, 8, 60)]


def test_cells_with_fewer_rounds_keep_theirs():
    samples = {("a", "x"): [1.0, 1.0, 1.0, 5.0], ("b", "y"): [2.0, 2.0], ("c", "z"): [3.0, 3.0, 3.0, 15.0]}
    assert steady_rounds(samples) == [0, 1, 2]
    assert steady(samples) == {("a", "x"): [1.0, 1.0, 1.0], ("b", "y"): [2.0, 2.0], ("c", "z"): [3.0, 3.0, 3.0]}


_CORE_DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <string.h>
#define POOL 8
@TIMING@
static volatile double sink;
static void spin(long n) { double x = 1.0; for (long i = 0; i < 64 * n; i++) { x = x * 1.0000001 + 1e-9; __asm__ __volatile__("" : "+x"(x)); } sink = x; }
static void spin2(long n) { spin(2 * n); }
static void snooze(long n) {  /* asleep, not on the CPU: a preempted thread's clock stops the same way */
  struct timespec t = {0, 200000};
  for (long i = 0; i < n; i++) nanosleep(&t, 0);
}
int main(void) {
  timed_t cells[] = {{"k1", "a", 0, spin, 0}, {"k1", "b", 0, spin2, 0}, {"k1", "c", 0, spin, 0},
                     {"k2", "a", 1, spin2, 0}, {"sleep", "s", 2, snooze, 0}};
  time_cells(cells, 5, 7, 2e5);
  return 0;
}
"""


@pytest.fixture(scope="module")
def core_output(tmp_path_factory):
    cc = shutil.which(c_kernels.CC) or shutil.which("cc")
    if cc is None:
        pytest.fail("no C compiler: apt-get install gcc")
    d = tmp_path_factory.mktemp("timing_core")
    (d / "core.c").write_text(_CORE_DRIVER.replace("@TIMING@", TIMING_C))
    subprocess.run([cc, "-std=c99", "-O2", "-Wall", "-Werror", "core.c", "-o", "core"], cwd=d, check=True)
    return subprocess.run([str(d / "core")], cwd=d, check=True, capture_output=True, text=True).stdout


def test_every_cell_is_timed_once_per_round(core_output):
    samples = timed_samples(core_output)
    assert set(samples) == {("k1", "a"), ("k1", "b"), ("k1", "c"), ("k2", "a"), ("sleep", "s")}
    assert all(len(xs) == 7 for xs in samples.values())
    lines = [p.split() for p in core_output.splitlines()]
    assert all(p[0] == "time" and len(p) == 5 for p in lines)
    rounds = [int(p[3]) for p in lines]
    assert rounds == sorted(rounds) and set(rounds) == set(range(7))


def test_a_groups_order_rotates_round_by_round(core_output):
    lines = [p.split() for p in core_output.splitlines()]
    for r in range(7):
        k1 = [p[2] for p in lines if p[1] == "k1" and int(p[3]) == r]
        assert k1 == ["abc"[(v + r) % 3] for v in range(3)]
    # groups keep their place: within a round, k1's runs, then k2's, then the sleeper's
    first = [p[1] for p in lines[:5]]
    assert first == ["k1", "k1", "k1", "k2", "sleep"]


def test_the_clock_is_the_threads_cpu_time(core_output):
    # 0.2 ms asleep per call: wall time would give about 2e5 ns; the CPU time of the call is the
    # system call's own, which no load on the machine can raise to 0.1 ms
    sleep = timed_samples(core_output)[("sleep", "s")]
    assert max(sleep) < 1e5
