#!/usr/bin/env python3
"""Prints the constant tables of include/embevo/math/elementary.hpp (exact arithmetic with the decimal module) and
the ziggurat's r and v (include/embevo/random/distributions.hpp).

Each value v is written as a pair of doubles (hi, lo): hi = v rounded to nearest, lo = (v - hi) rounded to nearest,
so hi + lo carries about 107 bits of v. The bits of 2/pi for the large-argument reduction of sin and cos are exact
integer arithmetic. Run: /usr/bin/python3 scripts/math_tables.py > /tmp/tables.txt, and paste.
"""
import math
from decimal import Decimal, getcontext

getcontext().prec = 420  # far beyond the 107 bits a pair holds (and the 1,300 bits of 2/pi below use integers)


def pi_decimal():
    # Machin: pi = 16 atan(1/5) - 4 atan(1/239)
    def atan_inv(n):
        x = Decimal(1) / n
        x2 = x * x
        term, total, k = x, x, 1
        eps = Decimal(10) ** (-getcontext().prec + 5)
        while abs(term) > eps:
            term *= -x2
            k += 2
            total += term / k
        return total
    return 16 * atan_inv(5) - 4 * atan_inv(239)


PI = pi_decimal()


def atan(x):
    x = Decimal(x)
    halvings = 0
    while abs(x) > Decimal("0.01"):
        x = x / (1 + (1 + x * x).sqrt())
        halvings += 1
    x2, term, total, k = x * x, x, x, 1
    eps = Decimal(10) ** (-getcontext().prec + 5)
    while abs(term) > eps:
        term *= -x2
        k += 2
        total += term / k
    return total * (2 ** halvings)


def exp(x):
    x = Decimal(x)
    total, term, k = Decimal(1), Decimal(1), 0
    eps = Decimal(10) ** (-getcontext().prec + 5)
    while abs(term) > eps:
        k += 1
        term = term * x / k
        total += term
    return total


LN2 = Decimal(2).ln()


def pair(v):
    hi = float(v)
    lo = float(v - Decimal(hi))
    return hi, lo


def fmt(x):
    return x.hex() if x != 0 else "0.0"


def main():
    print("// exp: 2^(j/128), j = 0..127, as {hi, lo}")
    for j in range(128):
        hi, lo = pair(exp(LN2 * j / 128))
        print(f"    {{{fmt(hi)}, {fmt(lo)}}},")
    print("// atan(k/16), pi/2 - atan(k/16), pi - atan(k/16), pi/2 + atan(k/16), k = 0..16, as {hi, lo}")
    for name, f in [("atan", lambda a: a), ("pi/2 - atan", lambda a: PI / 2 - a), ("pi - atan", lambda a: PI - a),
                    ("pi/2 + atan", lambda a: PI / 2 + a)]:
        print(f"// {name}")
        for k in range(17):
            hi, lo = pair(f(atan(Decimal(k) / 16)))
            print(f"    {{{fmt(hi)}, {fmt(lo)}}},")
    # 2/pi in binary: bits 1 .. 64*W after the point, as W 64-bit words (most significant first).
    words = 20
    scaled = int((2 / PI) * (Decimal(2) ** (64 * words)))  # prec 420 digits ~ 1395 bits > 1280
    print("// 2/pi, bits 1 .. 1280 after the binary point, 64 per word")
    for w in range(words):
        print(f"    0x{(scaled >> (64 * (words - 1 - w))) & ((1 << 64) - 1):016X}ULL,")
    for name, v in [("pi/2", PI / 2), ("ln2", LN2), ("1/ln2 * 128", 128 / LN2), ("2/pi", 2 / PI)]:
        hi, lo = pair(v)
        print(f"// {name}: {fmt(hi)} {fmt(lo)}")
    # Cody-Waite pieces: pi/2 = P1 + P2 + P3 with P1, P2 of 33 bits; ln2/128 = L1 + L2 with L1 of 32 bits.
    def pieces(v, bits, count):
        # v = p_1 + ... + p_count: each p_i but the last is the rest truncated to `bits` significant bits.
        out = []
        rest = v
        for _ in range(count - 1):
            exponent = math.frexp(float(rest))[1]
            piece = float(int(rest / Decimal(2) ** (exponent - bits)) * Decimal(2) ** (exponent - bits))
            out.append(piece)
            rest -= Decimal(piece)
        out.append(float(rest))
        return out
    print("// pi/2 pieces (33, 33, 33, 53 bits):", " ".join(fmt(p) for p in pieces(PI / 2, 33, 4)))
    print("// ln2/128 pieces (32, 53 bits):", " ".join(fmt(p) for p in pieces(LN2 / 128, 32, 2)))
    print("// ln2 pieces (32, 53 bits):", " ".join(fmt(p) for p in pieces(LN2, 32, 2)))
    ziggurat_constants()


def ziggurat_constants(layers=256):
    # The ziggurat's r (include/embevo/random/distributions.hpp): the root, by bisection, for which the recursion
    # x_{i+1} = f^-1(v / x_i + f(x_i)), f(x) = exp(-x^2/2), v = r f(r) + integral_r^inf f, leaves a top box
    # [0, x_{N-1}] x [f(x_{N-1}), 1] of area v. Double precision suffices: r to about 1e-16.
    f = lambda x: math.exp(-x * x / 2)
    tail = lambda r: math.sqrt(math.pi / 2) * math.erfc(r / math.sqrt(2))

    def top_excess(r):
        v = r * f(r) + tail(r)
        x = r
        for _ in range(1, layers - 1):
            y = v / x + f(x)
            if y >= 1:
                return -1.0
            x = math.sqrt(-2 * math.log(y))
        return x * (1 - f(x)) - v

    lo, hi = 3.0, 4.0
    for _ in range(200):
        mid = (lo + hi) / 2
        if top_excess(mid) < 0:
            lo = mid
        else:
            hi = mid
    r = (lo + hi) / 2
    print(f"// ziggurat ({layers} layers): r = {fmt(r)} ({r!r}), v = {fmt(r * f(r) + tail(r))}")


main()
