#!/usr/bin/env python3
"""Prints the constant tables of include/embevo/math/elementary.hpp (exact arithmetic with the decimal module).

Each value v is written as a pair of doubles (hi, lo): hi = v rounded to nearest, lo = (v - hi) rounded to nearest,
so hi + lo carries about 107 bits of v. The bits of 2/pi for the large-argument reduction of sin and cos are exact
integer arithmetic. Run: /usr/bin/python3 scripts/math_tables.py > /tmp/tables.txt, and paste.
"""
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
        out = []
        rest = v
        for _ in range(count - 1):
            hi = float(rest)
            m, e = __import__("math").frexp(hi)
            q = round(Decimal(m) * (1 << bits)) if False else int(Decimal(rest) / Decimal(2) ** (e - bits))
            piece = float(Decimal(q) * Decimal(2) ** (e - bits))
            out.append(piece)
            rest -= Decimal(piece)
        out.append(float(rest))
        return out
    print("// pi/2 pieces (33, 33, 33, 53 bits):", " ".join(fmt(p) for p in pieces(PI / 2, 33, 4)))
    print("// ln2/128 pieces (32, 53 bits):", " ".join(fmt(p) for p in pieces(LN2 / 128, 32, 2)))
    print("// ln2 pieces (32, 53 bits):", " ".join(fmt(p) for p in pieces(LN2, 32, 2)))


main()
