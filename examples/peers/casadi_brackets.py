#!/usr/bin/env python3
"""CasADi peer for the generated extended system (issue 14).

Builds the same Hall bracket set of the car with two trailers as strata (degree 3 and 4: the
brackets listed by `strata hall`, fields from examples/specs/car_two_trailers.toml, bracket
[f, g] = Dg f - Df g as in DESIGN.md §2) with CasADi SX, applies CasADi's CSE, generates C,
compiles it with `gcc -O3 -march=native`, checks its values against strata's generated code
(`cargo run --release -p strata-examples --example extended_values`) and times one evaluation
of all brackets (median and least of 7 runs of 2e6 calls), at the state 0.1, 0.3, 0.5, 0.7, 0.9 or the one
given (`--state 0.1,0.3,2.5,0.7,-0.9`: angles past π/4, where sines and cosines are reduced).

    pip install casadi
    cargo build --release -p strata-cli -p strata-examples --examples
    python3 examples/peers/casadi_brackets.py [--state x0,x1,x2,x3,x4]
"""
import json, os, subprocess, sys, tempfile

import casadi as ca

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STRATA = os.path.join(ROOT, "target", "release", "strata")
VALUES = os.path.join(ROOT, "target", "release", "examples", "extended_values")


def fields(x, p):
    th0, th1, th2 = x[2], x[3], x[4]
    d1, d2 = p[0], p[1]
    drive = ca.vertcat(ca.cos(th0), ca.sin(th0), 0, ca.sin(th0 - th1) / d1,
                       ca.cos(th0 - th1) * ca.sin(th1 - th2) / d2)
    turn = ca.vertcat(0, 0, 1, 0, 0)
    return [drive, turn]


def parse(s):
    """'[g1,[g1,g2]]' -> nested tuples of generator indices."""
    pos = 0

    def node():
        nonlocal pos
        if s[pos] == "g":
            pos += 1
            start = pos
            while pos < len(s) and s[pos].isdigit():
                pos += 1
            return int(s[start:pos]) - 1
        assert s[pos] == "["
        pos += 1
        a = node()
        assert s[pos] == ","
        pos += 1
        b = node()
        assert s[pos] == "]"
        pos += 1
        return (a, b)

    return node()


def extended(x, p, degree):
    g = fields(x, p)
    basis = json.loads(subprocess.check_output(
        [STRATA, "hall", "-m", "2", "-k", str(degree), "--format", "json"]))["elements"]
    memo = {}

    def field(t):
        if t in memo:
            return memo[t]
        if isinstance(t, int):
            v = g[t]
        else:
            f, h = field(t[0]), field(t[1])
            v = ca.mtimes(ca.jacobian(h, x), f) - ca.mtimes(ca.jacobian(f, x), h)
        memo[t] = v
        return v

    return ca.vertcat(*[field(parse(e["bracket"])) for e in basis])


HARNESS = r"""
#include <stdio.h>
#include <time.h>
int ext(const double** arg, double** res, long long int* iw, double* w, int mem);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(void) {
  double x[5], p[2] = {1.0, 1.0}, out[%(nout)d], w[%(nw)d + 1]; long long int iw[%(niw)d + 1];
  const double* arg[2] = {x, p}; double* res[1] = {out};
  const double x0[5] = {%(state)s};
  for (int i = 0; i < 5; i++) x[i] = x0[i];
  ext(arg, res, iw, w, 0);
  for (int i = 0; i < %(nout)d; i++) printf("%%.17g ", out[i]);
  printf("\n");
  double best[7]; volatile double sink = 0;
  for (int r = 0; r < 7; r++) {
    long n = 2000000; double t0 = now();
    for (long i = 0; i < n; i++) { x[0] = x0[0] + 1e-12 * (double)(i & 7); ext(arg, res, iw, w, 0); sink += out[i %% %(nout)d]; }
    best[r] = (now() - t0) / n * 1e9;
  }
  for (int a = 0; a < 7; a++) for (int b = a + 1; b < 7; b++) if (best[b] < best[a]) { double t = best[a]; best[a] = best[b]; best[b] = t; }
  printf("%%.1f %%.1f\n", best[3], best[0]);
  return sink == 12345.6789;
}
"""


def main():
    if not os.path.exists(STRATA) or not os.path.exists(VALUES):
        sys.exit("build first: cargo build --release -p strata-cli -p strata-examples --examples")
    state = "0.1,0.3,0.5,0.7,0.9"
    if len(sys.argv) == 3 and sys.argv[1] == "--state":
        state = sys.argv[2]
    elif len(sys.argv) != 1:
        sys.exit("usage: casadi_brackets.py [--state x0,x1,x2,x3,x4]")
    if len(state.split(",")) != 5:
        sys.exit(f"--state needs five numbers, not {state!r}")
    ours = json.loads(subprocess.check_output([VALUES, state]))
    x, p = ca.SX.sym("x", 5), ca.SX.sym("p", 2)
    for degree in (3, 4):
        # dense output, n × s column-major like strata's (CasADi writes only structural
        # nonzeros otherwise)
        e = ca.densify(ca.cse(extended(x, p, degree)))
        f = ca.Function("ext", [x, p], [e])
        with tempfile.TemporaryDirectory() as d:
            cg = ca.CodeGenerator("ext.c", {"with_header": False})
            cg.add(f)
            cg.generate(d + os.sep)
            with open(os.path.join(d, "h.c"), "w") as h:
                h.write(HARNESS % {"nout": e.numel(), "nw": f.sz_w(), "niw": f.sz_iw(),
                                  "state": state})
            exe = os.path.join(d, "bench")
            subprocess.check_call(["gcc", "-O3", "-march=native", "-o", exe,
                                   os.path.join(d, "h.c"), os.path.join(d, "ext.c"), "-lm"])
            lines = subprocess.check_output([exe]).decode().split("\n")
        values = [float(v) for v in lines[0].split()]
        want = ours[str(degree)]
        err = max(abs(a - b) for a, b in zip(values, want))
        assert len(values) == len(want) and err < 1e-12, (degree, err)
        median, least = lines[1].split()
        print(f"casadi {ca.__version__} car_two_trailers k{degree} at {state}: {len(values)} outputs, "
              f"{f.n_instructions()} instructions, {median} ns/call median of 7 (least {least}), "
              f"max |casadi - strata| = {err:.1e}")


if __name__ == "__main__":
    main()
