// Portable elementary functions: exp, log, sin, cos, sincos and atan2 in double precision, written with IEEE-754
// additions, multiplications, divisions and integer operations only, in a fixed order. IEEE-754 rounds each of those
// operations correctly, so every platform and compiler that evaluates them as written (round to nearest, no excess
// precision, no contraction of a*b + c into a fused multiply-add) returns the same bits, unlike the C library, whose
// results differ between glibc versions, macOS and Windows. docs/math.md states the conditions and the error bounds
// (measured against long-double references over millions of arguments in tests/math/elementary.cpp).
//
// Contraction: GCC's default in GNU mode, -ffp-contract=fast, fuses a*b + c where the target has FMA (aarch64;
// x86 with -mfma or -march=haswell), which changes bits. The embevo CMake target passes -ffp-contract=off for GCC and
// Clang; with Clang the functions below also switch contraction off themselves (#pragma clang fp contract(off)),
// whatever the flags. A GCC user who builds without the target must pass -ffp-contract=off (or -std=c++20, whose
// ISO mode turns it off).
//
// Methods (each documented with its function):
//   exp:    x = (128 k + j) ln2/128 + r, |r| <= ln2/256; 2^(j/128) from a table of (hi, lo) pairs; e^r - 1 by its
//           Taylor polynomial of degree 5; scaled by 2^k in two exact steps.
//   log:    x = 2^k m, m in [sqrt(2)/2, sqrt(2)); log m = 2 atanh(s), s = (m - 1)/(m + 1), by its series to s^23.
//   sincos: x = n pi/2 + r, |r| <= pi/4, by a four-piece Cody-Waite reduction for |x| < 2^20 and an exact
//           Payne-Hanek reduction (1,280 bits of 2/pi, 128-bit integer products) above; Taylor polynomials to r^17
//           (sin) and r^16 (cos) on the double-double r.
//   atan2:  the octant by comparisons; t = min/max in [0, 1]; atan t = atan c + atan u with c = k/16 the nearest
//           sixteenth (a table of atan c, pi/2 -+ atan c, pi - atan c as (hi, lo) pairs) and u = (t - c)/(1 + tc),
//           its numerator exact; atan u by its series to u^15.
// The tables are exact to about 107 bits; scripts/math_tables.py regenerates them (Python's decimal module).
#pragma once

#include <bit>
#include <cfloat>
#include <cstdint>
#include <limits>

#if defined(__clang__)
#define EMBEVO_MATH_NO_CONTRACT _Pragma("clang fp contract(off)")
#else
#define EMBEVO_MATH_NO_CONTRACT
#endif

namespace embevo::math {

static_assert(FLT_EVAL_METHOD == 0, "embevo/math needs double arithmetic without excess precision (SSE2, any 64-bit "
                                    "target); x87 arithmetic (FLT_EVAL_METHOD 2) would change the results");
static_assert(std::numeric_limits<double>::is_iec559, "embevo/math needs IEEE-754 binary64 doubles");

// sin x and cos x of one argument.
struct SinCos {
  double sin;
  double cos;
};

namespace detail {

struct Pair {  // hi + lo, |lo| <= ulp(hi) / 2
  double hi;
  double lo;
};

// 2^(j/128) = kExp2Hi[j] + kExp2Lo[j], j = 0 .. 127 (two arrays, so that vectorized loops can gather them).
inline constexpr double kExp2Hi[128] = {
    0x1.0000000000000p+0, 0x1.0163da9fb3335p+0, 0x1.02c9a3e778061p+0, 0x1.04315e86e7f85p+0,
    0x1.059b0d3158574p+0, 0x1.0706b29ddf6dep+0, 0x1.0874518759bc8p+0, 0x1.09e3ecac6f383p+0,
    0x1.0b5586cf9890fp+0, 0x1.0cc922b7247f7p+0, 0x1.0e3ec32d3d1a2p+0, 0x1.0fb66affed31bp+0,
    0x1.11301d0125b51p+0, 0x1.12abdc06c31ccp+0, 0x1.1429aaea92de0p+0, 0x1.15a98c8a58e51p+0,
    0x1.172b83c7d517bp+0, 0x1.18af9388c8deap+0, 0x1.1a35beb6fcb75p+0, 0x1.1bbe084045cd4p+0,
    0x1.1d4873168b9aap+0, 0x1.1ed5022fcd91dp+0, 0x1.2063b88628cd6p+0, 0x1.21f49917ddc96p+0,
    0x1.2387a6e756238p+0, 0x1.251ce4fb2a63fp+0, 0x1.26b4565e27cddp+0, 0x1.284dfe1f56381p+0,
    0x1.29e9df51fdee1p+0, 0x1.2b87fd0dad990p+0, 0x1.2d285a6e4030bp+0, 0x1.2ecafa93e2f56p+0,
    0x1.306fe0a31b715p+0, 0x1.32170fc4cd831p+0, 0x1.33c08b26416ffp+0, 0x1.356c55f929ff1p+0,
    0x1.371a7373aa9cbp+0, 0x1.38cae6d05d866p+0, 0x1.3a7db34e59ff7p+0, 0x1.3c32dc313a8e5p+0,
    0x1.3dea64c123422p+0, 0x1.3fa4504ac801cp+0, 0x1.4160a21f72e2ap+0, 0x1.431f5d950a897p+0,
    0x1.44e086061892dp+0, 0x1.46a41ed1d0057p+0, 0x1.486a2b5c13cd0p+0, 0x1.4a32af0d7d3dep+0,
    0x1.4bfdad5362a27p+0, 0x1.4dcb299fddd0dp+0, 0x1.4f9b2769d2ca7p+0, 0x1.516daa2cf6642p+0,
    0x1.5342b569d4f82p+0, 0x1.551a4ca5d920fp+0, 0x1.56f4736b527dap+0, 0x1.58d12d497c7fdp+0,
    0x1.5ab07dd485429p+0, 0x1.5c9268a5946b7p+0, 0x1.5e76f15ad2148p+0, 0x1.605e1b976dc09p+0,
    0x1.6247eb03a5585p+0, 0x1.6434634ccc320p+0, 0x1.6623882552225p+0, 0x1.68155d44ca973p+0,
    0x1.6a09e667f3bcdp+0, 0x1.6c012750bdabfp+0, 0x1.6dfb23c651a2fp+0, 0x1.6ff7df9519484p+0,
    0x1.71f75e8ec5f74p+0, 0x1.73f9a48a58174p+0, 0x1.75feb564267c9p+0, 0x1.780694fde5d3fp+0,
    0x1.7a11473eb0187p+0, 0x1.7c1ed0130c132p+0, 0x1.7e2f336cf4e62p+0, 0x1.80427543e1a12p+0,
    0x1.82589994cce13p+0, 0x1.8471a4623c7adp+0, 0x1.868d99b4492edp+0, 0x1.88ac7d98a6699p+0,
    0x1.8ace5422aa0dbp+0, 0x1.8cf3216b5448cp+0, 0x1.8f1ae99157736p+0, 0x1.9145b0b91ffc6p+0,
    0x1.93737b0cdc5e5p+0, 0x1.95a44cbc8520fp+0, 0x1.97d829fde4e50p+0, 0x1.9a0f170ca07bap+0,
    0x1.9c49182a3f090p+0, 0x1.9e86319e32323p+0, 0x1.a0c667b5de565p+0, 0x1.a309bec4a2d33p+0,
    0x1.a5503b23e255dp+0, 0x1.a799e1330b358p+0, 0x1.a9e6b5579fdbfp+0, 0x1.ac36bbfd3f37ap+0,
    0x1.ae89f995ad3adp+0, 0x1.b0e07298db666p+0, 0x1.b33a2b84f15fbp+0, 0x1.b59728de5593ap+0,
    0x1.b7f76f2fb5e47p+0, 0x1.ba5b030a1064ap+0, 0x1.bcc1e904bc1d2p+0, 0x1.bf2c25bd71e09p+0,
    0x1.c199bdd85529cp+0, 0x1.c40ab5fffd07ap+0, 0x1.c67f12e57d14bp+0, 0x1.c8f6d9406e7b5p+0,
    0x1.cb720dcef9069p+0, 0x1.cdf0b555dc3fap+0, 0x1.d072d4a07897cp+0, 0x1.d2f87080d89f2p+0,
    0x1.d5818dcfba487p+0, 0x1.d80e316c98398p+0, 0x1.da9e603db3285p+0, 0x1.dd321f301b460p+0,
    0x1.dfc97337b9b5fp+0, 0x1.e264614f5a129p+0, 0x1.e502ee78b3ff6p+0, 0x1.e7a51fbc74c83p+0,
    0x1.ea4afa2a490dap+0, 0x1.ecf482d8e67f1p+0, 0x1.efa1bee615a27p+0, 0x1.f252b376bba97p+0,
    0x1.f50765b6e4540p+0, 0x1.f7bfdad9cbe14p+0, 0x1.fa7c1819e90d8p+0, 0x1.fd3c22b8f71f1p+0,
};
inline constexpr double kExp2Lo[128] = {
    0.0, 0x1.b61299ab8cdb7p-54, -0x1.19083535b085dp-56, -0x1.0a31c1977c96ep-54,
    0x1.d73e2a475b465p-55, -0x1.c91dfe2b13c27p-55, 0x1.186be4bb284ffp-57, 0x1.1487818316136p-54,
    0x1.8a62e4adc610bp-54, 0x1.01edc16e24f71p-54, 0x1.03a1727c57b53p-59, -0x1.b9bedc44ebd7bp-57,
    -0x1.6c51039449b3ap-54, -0x1.1b514b36ca5c7p-58, -0x1.32fbf9af1369ep-54, 0x1.2406ab9eeab0ap-55,
    -0x1.19041b9d78a76p-55, -0x1.11023d1970f6cp-54, 0x1.e5b4c7b4968e4p-55, -0x1.95386352ef607p-54,
    0x1.e016e00a2643cp-54, -0x1.1df98027bb78cp-54, 0x1.dc775814a8495p-55, 0x1.2a97e9494a5eep-55,
    0x1.9b07eb6c70573p-54, 0x1.ac155bef4f4a4p-55, 0x1.2bd339940e9d9p-55, -0x1.a4c3a8c3f0d7ep-54,
    0x1.612e8afad1255p-55, -0x1.10adcd6381aa4p-59, 0x1.0024754db41d5p-54, 0x1.1ca0f45d52383p-56,
    0x1.6f46ad23182e4p-55, 0x1.a9ce78e18047cp-55, 0x1.32721843659a6p-54, -0x1.b5cee5c4e4628p-55,
    -0x1.63aeabf42eae2p-54, -0x1.e958d3c9904bdp-54, -0x1.5e436d661f5e3p-56, -0x1.efff8375d29c3p-54,
    0x1.ada0911f09ebcp-55, -0x1.7d023f956f9f3p-54, -0x1.ef3691c309278p-58, -0x1.1c7dde35f7999p-55,
    0x1.89b7a04ef80d0p-59, 0x1.c944bd1648a76p-54, 0x1.3c1a3b69062f0p-56, 0x1.9cb62f3d1be56p-54,
    0x1.d4397afec42e2p-56, 0x1.8ecdbbc6a7833p-54, -0x1.4b309d25957e3p-54, -0x1.f768569bd93efp-55,
    -0x1.07abe1db13cadp-55, -0x1.d689cefede59bp-55, 0x1.9bb2c011d93adp-54, 0x1.295e15b9a1de8p-55,
    0x1.6324c054647adp-54, 0x1.c4b1b816986a2p-60, 0x1.ba6f93080e65ep-54, -0x1.3e2429b56de47p-54,
    -0x1.383c17e40b497p-54, -0x1.c483c759d8933p-55, -0x1.bb60987591c34p-54, 0x1.038ae44f73e65p-57,
    -0x1.bdd3413b26456p-54, -0x1.2895667ff0b0dp-56, -0x1.bbe3a683c88abp-57, -0x1.83c0f25860ef6p-55,
    -0x1.16e4786887a99p-55, -0x1.0a8d96c65d53cp-54, -0x1.0245957316dd3p-54, 0x1.866b80a02162dp-54,
    -0x1.41577ee04992fp-55, 0x1.f124cd1164dd6p-54, 0x1.05d02ba15797ep-56, -0x1.27c86626d972bp-54,
    -0x1.d4c1dd41532d8p-54, -0x1.8d684a341cdfbp-55, -0x1.fc6f89bd4f6bap-54, 0x1.994c2f37cb53ap-54,
    0x1.6e9f156864b27p-54, -0x1.0d55e32e9e3aap-56, 0x1.5cc13a2e3976cp-55, -0x1.dd6792e582524p-54,
    -0x1.75fc781b57ebcp-57, -0x1.64b7c96a5f039p-56, -0x1.d185b7c1b85d1p-54, -0x1.173bd91cee632p-54,
    0x1.c7c46b071f2bep-56, 0x1.824ca78e64c6ep-56, -0x1.359495d1cd533p-54, 0x1.6305c7ddc36abp-54,
    -0x1.d2f6edb8d41e1p-54, 0x1.bcb7ecac563c7p-54, 0x1.0fac90ef7fd31p-54, -0x1.f9234cae76cd0p-55,
    0x1.7a1cd345dcc81p-54, -0x1.bdef54c80e425p-54, -0x1.2805e3084d708p-57, -0x1.c71dfbbba6de3p-54,
    -0x1.5584f7e54ac3bp-56, -0x1.efcd30e54292ep-54, 0x1.23dd07a2d9e84p-55, -0x1.efdca3f6b9c73p-54,
    0x1.11065895048ddp-55, 0x1.b4537e083c60ap-54, 0x1.2884dff483cadp-54, 0x1.1acbc48805c44p-56,
    0x1.503cbd1e949dbp-56, -0x1.dd83b53829d72p-55, -0x1.cbc3743797a9cp-54, -0x1.d487b719d8578p-54,
    0x1.2ed02d75b3707p-55, -0x1.11ec18beddfe8p-54, 0x1.c2300696db532p-54, 0x1.2da5778f018c3p-54,
    -0x1.1a5cd4f184b5cp-54, -0x1.7b627817a1496p-54, 0x1.39e8980a9cc8fp-55, 0x1.2d522ca0c8de2p-54,
    -0x1.e9c23179c2893p-54, -0x1.c93f3b411ad8cp-54, 0x1.dc7f486a4b6b0p-54, 0x1.3a1a5bf0d8e43p-54,
    0x1.9d3e12dd8a18bp-54, -0x1.dbb12d006350ap-54, 0x1.74853f3a5931ep-55, 0x1.2eb74966579e7p-57,
};

// For k = 0 .. 16 and c = k/16: atan c, pi/2 - atan c, pi - atan c, pi/2 + atan c (the four octant bases of atan2).
inline constexpr Pair kAtanTable[4 * 17] = {
    {0.0, 0.0},
    {0x1.ff55bb72cfdeap-5, -0x1.c934d86d23f1dp-60},
    {0x1.fd5ba9aac2f6ep-4, -0x1.cd37686760c17p-59},
    {0x1.7b97b4bce5b02p-3, 0x1.347b0b4f881cap-58},
    {0x1.f5b75f92c80ddp-3, 0x1.8ab6e3cf7afbdp-57},
    {0x1.362773707ebccp-2, -0x1.963a544b672d8p-57},
    {0x1.6f61941e4def1p-2, -0x1.c63aae6f6e918p-56},
    {0x1.a64eec3cc23fdp-2, -0x1.24dec1b50b7ffp-56},
    {0x1.dac670561bb4fp-2, 0x1.a2b7f222f65e2p-56},
    {0x1.0657e94db30d0p-1, -0x1.d5b495f6349e6p-56},
    {0x1.1e00babdefeb4p-1, -0x1.928df287a668fp-58},
    {0x1.345f01cce37bbp-1, 0x1.1021137c71102p-55},
    {0x1.4978fa3269ee1p-1, 0x1.2419a87f2a458p-56},
    {0x1.5d58987169b18p-1, 0x1.0028e4bc5e7cap-57},
    {0x1.700a7c5784634p-1, -0x1.8c34d25aadef6p-56},
    {0x1.819d0b7158a4dp-1, -0x1.bf76229d3b917p-56},
    {0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55},
    {0x1.921fb54442d18p+0, 0x1.1a62633145c07p-54},
    {0x1.82250768ac529p+0, -0x1.e78c96d05afcbp-58},
    {0x1.7249faa996a21p+0, 0x1.a8cc1e7480c68p-54},
    {0x1.62acbeaca61b8p+0, 0x1.c6ac9f134fa91p-60},
    {0x1.5368c951e9cfdp+0, -0x1.96f47948a99f1p-54},
    {0x1.4495d86823225p+0, 0x1.4d29adbab2a62p-54},
    {0x1.3647503caf55cp+0, 0x1.17e21d9a42c9ap-55},
    {0x1.288bfa3512419p+0, 0x1.8e684e7a2281bp-56},
    {0x1.1b6e192ebbe44p+0, 0x1.b1b466a88828ep-54},
    {0x1.0ef3c09d694b0p+0, 0x1.8fcf88aed2e80p-54},
    {0x1.031f57e54adbep+0, 0x1.338b4259c0270p-54},
    {0x1.efe068bba2275p-1, 0x1.24a3b2e61a70bp-55},
    {0x1.dac670561bb4fp-1, 0x1.a2b7f222f65e2p-55},
    {0x1.c6e6d2171bf18p-1, 0x1.f4ba8d3373e1bp-55},
    {0x1.b434ee31013fdp-1, -0x1.0520d0701d877p-55},
    {0x1.a2a25f172cfe4p-1, -0x1.d700509dad6cep-56},
    {0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55},
    {0x1.921fb54442d18p+1, 0x1.1a62633145c07p-53},
    {0x1.8a225e5677921p+1, -0x1.820b331ddff7bp-53},
    {0x1.8234d7f6ecb9dp+1, -0x1.3cd17e5a39792p-54},
    {0x1.7a6639f874768p+1, 0x1.217d15ad92ff1p-54},
    {0x1.72c43f4b1650ap+1, 0x1.c1b6f4f44e10bp-53},
    {0x1.6b5ac6d632f9fp+1, -0x1.9873ef1407997p-54},
    {0x1.643382c07913ap+1, 0x1.a65371fe67254p-54},
    {0x1.5d55d7bcaa899p+1, -0x1.4101c49818cf9p-53},
    {0x1.56c6e7397f5aep+1, 0x1.660b64ece6f4bp-53},
    {0x1.5089baf0d60e4p+1, 0x1.5518f5f00c544p-53},
    {0x1.4a9f8694c6d6bp+1, 0x1.26f6d2c582f3bp-53},
    {0x1.4507f4d109f29p+1, 0x1.d65a1e52297c6p-53},
    {0x1.3fc176b7a8560p+1, -0x1.441a3bd3f1083p-58},
    {0x1.3ac98f27e8652p+1, 0x1.0a5fd4e57fd8ap-53},
    {0x1.361d162e61b8bp+1, 0x1.4be8fd7c9b7e6p-53},
    {0x1.31b87267eca85p+1, 0x1.49449e13b4ca7p-55},
    {0x1.2d97c7f3321d2p+1, 0x1.a79394c9e8a0ap-54},
    {0x1.921fb54442d18p+0, 0x1.1a62633145c07p-54},
    {0x1.a21a631fd9508p+0, -0x1.acc270306ecf6p-54},
    {0x1.b1f56fdeef00fp+0, 0x1.17f14fdc1574cp-55},
    {0x1.c192abdbdf879p+0, -0x1.d255ec19c1bddp-54},
    {0x1.d0d6a1369bd34p+0, -0x1.a23602a65700cp-57},
    {0x1.dfa992206280bp+0, 0x1.cf36314fb1b58p-55},
    {0x1.edf81a4bd64d4p+0, 0x1.a8d3b7956a1c1p-54},
    {0x1.fbb3705373617p+0, 0x1.d12ab2c402e07p-54},
    {0x1.0468a8ace4df6p+1, 0x1.0620bf7406affp-55},
    {0x1.0aa5d4f58e2c0p+1, 0x1.49ea7b677131bp-55},
    {0x1.109009519d639p+1, 0x1.01398408cb59ep-54},
    {0x1.16279b155a47bp+1, -0x1.76344c4206ddfp-56},
    {0x1.1b6e192ebbe44p+1, 0x1.b1b466a88828ep-53},
    {0x1.206600be7bd52p+1, 0x1.3a677fc8d1900p-54},
    {0x1.251279b802819p+1, 0x1.6eaa5d3534893p-55},
    {0x1.29771d7e7791fp+1, 0x1.55426d44fb6e1p-53},
    {0x1.2d97c7f3321d2p+1, 0x1.a79394c9e8a0ap-54},
};

// 2/pi in binary, bits 1 .. 1280 after the point, 64 per word, most significant first.
inline constexpr std::uint64_t kTwoOverPiBits[20] = {
    0xA2F9836E4E441529ULL,
    0xFC2757D1F534DDC0ULL,
    0xDB6295993C439041ULL,
    0xFE5163ABDEBBC561ULL,
    0xB7246E3A424DD2E0ULL,
    0x06492EEA09D1921CULL,
    0xFE1DEB1CB129A73EULL,
    0xE88235F52EBB4484ULL,
    0xE99C7026B45F7E41ULL,
    0x3991D639835339F4ULL,
    0x9C845F8BBDF9283BULL,
    0x1FF897FFDE05980FULL,
    0xEF2F118B5A0A6D1FULL,
    0x6D367ECF27CB09B7ULL,
    0x4F463F669E5FEA2DULL,
    0x7527BAC7EBE5F17BULL,
    0x3D0739F78A5292EAULL,
    0x6BFB5FB11F8D5D08ULL,
    0x56033046FC7B6BABULL,
    0xF0CFBC209AF4361DULL,
};

[[nodiscard]] constexpr std::uint64_t bits_of(double x) noexcept { return std::bit_cast<std::uint64_t>(x); }
[[nodiscard]] constexpr double from_bits(std::uint64_t b) noexcept { return std::bit_cast<double>(b); }
[[nodiscard]] constexpr double abs(double x) noexcept { return from_bits(bits_of(x) & ~(std::uint64_t{1} << 63)); }
[[nodiscard]] constexpr double copysign(double magnitude, double sign) noexcept {
  return from_bits((bits_of(magnitude) & ~(std::uint64_t{1} << 63)) | (bits_of(sign) & (std::uint64_t{1} << 63)));
}
[[nodiscard]] constexpr bool signbit(double x) noexcept { return (bits_of(x) >> 63) != 0; }
// 2^k for k in [-1022, 1023], exactly.
[[nodiscard]] constexpr double pow2(std::int64_t k) noexcept {
  return from_bits(static_cast<std::uint64_t>(k + 1023) << 52);
}
// The nearest integer to x (ties to even), |x| < 2^51, as a double: the addition of 1.5 * 2^52 rounds at the units.
[[nodiscard]] constexpr double round_to_integer(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  constexpr double shifter = 0x1.8p52;
  return (x + shifter) - shifter;
}

// s + e = a + b exactly (Knuth's TwoSum).
constexpr void two_sum(double a, double b, double& s, double& e) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// p + e = a * b exactly (Dekker's product with Veltkamp's splitting; |a|, |b| < 2^995).
constexpr void two_product(double a, double b, double& p, double& e) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  constexpr double splitter = 0x1.0p27 + 1.0;
  const double ca = splitter * a;
  const double ah = ca - (ca - a);
  const double al = a - ah;
  const double cb = splitter * b;
  const double bh = cb - (cb - b);
  const double bl = b - bh;
  p = a * b;
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

// The 64 bits of 2/pi from bit `position` (1 = the first after the point) on; bits before the point are 0.
[[nodiscard]] constexpr std::uint64_t two_over_pi_bits(int position) noexcept {
  const int offset = position - 1;
  if (offset < 0) return kTwoOverPiBits[0] >> static_cast<unsigned>(-offset);
  const int word = offset / 64;
  const int shift = offset % 64;
  const std::uint64_t high = kTwoOverPiBits[word] << static_cast<unsigned>(shift);
  return shift == 0 ? high : high | (kTwoOverPiBits[word + 1] >> static_cast<unsigned>(64 - shift));
}

// r = x - n pi/2 as the double-double hi + lo, |r| <= pi/4 (a little more at the rounding boundary), and n mod 4.
struct Reduced {
  double hi;
  double lo;
  int quadrant;
};

// Cody-Waite for 0 <= x <= 2^20: pi/2 = P1 + P2 + P3 + P4 with P1..P3 of 33 bits, so n P1, n P2, n P3 are exact for
// n < 2^20, and x - n P1 is exact (Sterbenz); the rest is accumulated as a double-double.
[[nodiscard]] inline Reduced reduce_cody_waite(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  constexpr double two_over_pi = 0x1.45f306dc9c883p-1;
  constexpr double p1 = 0x1.921fb54400000p+0;
  constexpr double p2 = 0x1.0b4611a600000p-34;
  constexpr double p3 = 0x1.3198a2e000000p-69;
  constexpr double p4 = 0x1.b839a252049c1p-104;
  const double n = round_to_integer(x * two_over_pi);
  const double a = x - n * p1;
  double hi = 0.0;
  double lo = 0.0;
  two_sum(a, -(n * p2), hi, lo);
  double hi2 = 0.0;
  double e2 = 0.0;
  two_sum(hi, -(n * p3), hi2, e2);
  lo = (lo + e2) - n * p4;
  double r_hi = 0.0;
  double r_lo = 0.0;
  two_sum(hi2, lo, r_hi, r_lo);
  return {r_hi, r_lo, static_cast<int>(static_cast<std::int64_t>(n) & 3)};
}

// Payne-Hanek for finite x >= 2^20: x = m 2^e with the integer m < 2^53; x 2/pi mod 4 needs only the bits of 2/pi
// from position e - 1 on (the earlier ones add multiples of 4), 192 of them; m times those, mod 2^192, holds the
// quadrant in its top two bits and 190 bits of the fraction (error < 2^-137).
[[nodiscard]] inline Reduced reduce_payne_hanek(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  __extension__ using U128 = unsigned __int128;
  __extension__ using I128 = __int128;
  const std::uint64_t b = bits_of(x);
  const int e = static_cast<int>(b >> 52) - 1075;
  const std::uint64_t m = (b & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const int first = e - 1;
  const std::uint64_t w0 = two_over_pi_bits(first);
  const std::uint64_t w1 = two_over_pi_bits(first + 64);
  const std::uint64_t w2 = two_over_pi_bits(first + 128);
  const U128 p2 = static_cast<U128>(m) * w2;
  const U128 p1 = static_cast<U128>(m) * w1;
  const std::uint64_t p0 = m * w0;  // mod 2^64
  const std::uint64_t r2 = static_cast<std::uint64_t>(p2);
  const U128 middle = (p2 >> 64) + static_cast<std::uint64_t>(p1);
  const std::uint64_t r1 = static_cast<std::uint64_t>(middle);
  const std::uint64_t r0 = static_cast<std::uint64_t>(p1 >> 64) + p0 + static_cast<std::uint64_t>(middle >> 64);
  int quadrant = static_cast<int>(r0 >> 62);
  // The fraction's top 128 bits as a signed number: a fraction >= 1/2 becomes fraction - 1 and the next quadrant.
  const U128 fraction = (static_cast<U128>((r0 << 2) | (r1 >> 62)) << 64) | ((r1 << 2) | (r2 >> 62));
  const auto f = static_cast<I128>(fraction);
  if (f < 0) ++quadrant;
  const auto f_hi = static_cast<double>(f);
  const auto f_lo = static_cast<double>(f - static_cast<I128>(f_hi));
  const double y_hi = f_hi * 0x1.0p-128;  // y = f 2^-128 in [-1/2, 1/2), exact scalings
  const double y_lo = f_lo * 0x1.0p-128;
  constexpr double pio2_hi = 0x1.921fb54442d18p+0;
  constexpr double pio2_lo = 0x1.1a62633145c07p-54;
  double p = 0.0;
  double err = 0.0;
  two_product(y_hi, pio2_hi, p, err);
  err += y_hi * pio2_lo + y_lo * pio2_hi;
  double r_hi = 0.0;
  double r_lo = 0.0;
  two_sum(p, err, r_hi, r_lo);
  return {r_hi, r_lo, quadrant & 3};
}

// sin and cos of r = hi + lo, |r| <= pi/4 + a little: Taylor polynomials to r^17 and r^16 (the first omitted terms
// are below 2^-63 relative there); cos as w + ((1 - w) - z/2 + ...), w = 1 - z/2, which recovers w's rounding.
[[nodiscard]] inline SinCos sincos_reduced(double hi, double lo) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  const double z = hi * hi;
  // sin r = r + r z S(z), S = -1/3! + z/5! - ... ; cos r = 1 - z/2 + z^2 C(z), C = 1/4! - z/6! + ...
  const double s = -0x1.5555555555555p-3 +
                   z * (0x1.1111111111111p-7 +
                        z * (-0x1.a01a01a01a01ap-13 +
                             z * (0x1.71de3a556c734p-19 +
                                  z * (-0x1.ae64567f544e4p-26 +
                                       z * (0x1.6124613a86d09p-33 +
                                            z * (-0x1.ae7f3e733b81fp-41 + z * 0x1.952c77030ad4ap-49))))));
  const double c = 0x1.5555555555555p-5 +
                   z * (-0x1.6c16c16c16c17p-10 +
                        z * (0x1.a01a01a01a01ap-16 +
                             z * (-0x1.27e4fb7789f5cp-22 +
                                  z * (0x1.1eed8eff8d898p-29 +
                                       z * (-0x1.93974a8c07c9dp-37 + z * 0x1.ae7f3e733b81fp-45)))));
  const double sin_r = hi + (hi * z * s + lo * (1.0 - 0.5 * z));
  const double half_z = 0.5 * z;
  const double w = 1.0 - half_z;
  const double cos_r = w + (((1.0 - w) - half_z) + (z * z * c - hi * lo));
  return {sin_r, cos_r};
}

// One step of the atan2 core on magnitudes: the octant base and atan u (see atan2).
[[nodiscard]] inline double atan2_magnitudes(double ay, double ax, bool x_negative) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  // Both infinite: the ratio 1 (pi/4 and 3pi/4); one infinite: the other is treated as 0. Both 0: the ratio 0.
  const bool y_inf = ay == __builtin_inf();
  const bool x_inf = ax == __builtin_inf();
  if (y_inf || x_inf) {
    ay = y_inf ? 1.0 : 0.0;
    ax = x_inf ? 1.0 : 0.0;
  }
  const bool swapped = ay > ax;
  double big = swapped ? ay : ax;
  double small = swapped ? ax : ay;
  if (big == 0.0) big = 1.0;  // atan2(+-0, +-0): the ratio 0
  // Only the ratio matters: scale both by powers of 2 that bring big into [1, 2), so that the splittings and exact
  // products below neither overflow nor underflow. Exact, except for a small that becomes subnormal (a ratio below
  // 2^-1022, whose result is then rounded like any subnormal).
  const double pre = big < 0x1.0p-1000 ? 0x1.0p+128 : 1.0;
  big *= pre;
  small *= pre;
  const std::int64_t e = static_cast<std::int64_t>(bits_of(big) >> 52) - 1023;
  const double f1 = pow2(-e / 2);
  const double f2 = pow2(-e - (-e / 2));
  big = big * f1 * f2;
  small = small * f1 * f2;
  const double t = small / big;  // in [0, 1]
  // k = 0 below 1/16 (u = t), else the nearest sixteenth, so that atan c >= 2|u| and the sum never cancels.
  const int k = t < 0.0625 ? 0 : static_cast<int>(t * 16.0 + 0.5);
  const double c = k * 0.0625;
  // u = (small - c big) / (big + c small). The numerator is exact: c big = k (bh + bl) / 16 with both k bh and k bl
  // exact, and small - k bh / 16 is exact (Sterbenz: small and c big are within a factor 3/2 when k >= 1).
  constexpr double splitter = 0x1.0p27 + 1.0;
  const double cb = splitter * big;
  const double bh = cb - (cb - big);
  const double bl = big - bh;
  const double kd = static_cast<double>(k);
  const double numerator = (small - (kd * bh) * 0.0625) - (kd * bl) * 0.0625;
  const double denominator = big + c * small;
  // u = numerator / denominator as a double-double from one division: u = numerator * (1 / denominator), then its
  // error u_lo = (numerator - u denominator) / denominator, with the product exact and the quotient approximated by
  // the same reciprocal (u_lo is a correction of relative size 2^-52; its own error is far below an ulp of u).
  const double inverse = 1.0 / denominator;
  const double u_approx = numerator * inverse;
  // Below 2^-900 the product's error term would underflow; there u is the correctly rounded quotient instead.
  const bool tiny = abs(u_approx) < 0x1.0p-900;
  const double u = tiny ? numerator / denominator : u_approx;
  double product = 0.0;
  double product_error = 0.0;
  two_product(u, denominator, product, product_error);
  const double u_lo = tiny ? 0.0 : ((numerator - product) - product_error) * inverse;
  const double z = u * u;
  // atan u = u + u z P(z), P = -1/3 + z/5 - z^2/7 + ... to z^6/15 (|u| < 1/16: the omitted u^17/17 < 2^-68 u).
  const double p = -0x1.5555555555555p-2 +
                   z * (0x1.999999999999ap-3 +
                        z * (-0x1.2492492492492p-3 +
                             z * (0x1.c71c71c71c71cp-4 +
                                  z * (-0x1.745d1745d1746p-4 +
                                       z * (0x1.3b13b13b13b14p-4 - z * 0x1.1111111111111p-4)))));
  const int octant = (x_negative ? 2 : 0) + (swapped ? 1 : 0);
  // Octant 0: atan c + atan u; 1: pi/2 - atan c - atan u; 2: pi - atan c - atan u; 3: pi/2 + atan c + atan u.
  const Pair base = kAtanTable[octant * 17 + k];
  const bool add = octant == 0 || octant == 3;
  const double su = add ? u : -u;
  const double su_lo = add ? u_lo : -u_lo;
  return base.hi + (su + (base.lo + (su_lo + su * z * p)));
}

}  // namespace detail

// e^x. Error <= 0.52 ulp for normal results (measured maximum in docs/math.md); subnormal results are rounded twice
// (<= 1 ulp of the subnormal spacing). exp(+-0) = 1 exactly; overflow gives +inf (x > 709.78), underflow +0
// (x < -745.13); exp(-inf) = +0, exp(+inf) = +inf, NaN gives NaN.
[[nodiscard]] constexpr double exp(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  constexpr double inv_ln2_128 = 0x1.71547652b82fep+7;  // 128 / ln 2
  constexpr double ln2_128_hi = 0x1.62e42fee00000p-8;   // ln 2 / 128, 32 bits: n * hi is exact for |n| < 2^21
  constexpr double ln2_128_lo = 0x1.a39ef35793c76p-40;
  // Branch-free, with the tests on the bits (integer selects, which compilers if-convert and vectorize): beyond
  // |x| = 746 the result is 0 or inf anyway, so |x| is clamped there to keep n and 2^k in range.
  const std::uint64_t b = detail::bits_of(x);
  const std::uint64_t magnitude = b & ~(std::uint64_t{1} << 63);
  const bool is_nan = magnitude > 0x7FF0000000000000ULL;
  constexpr std::uint64_t limit = 0x4087500000000000ULL;  // 746.0
  const std::uint64_t clamped = (magnitude > limit ? limit : magnitude) | (b & (std::uint64_t{1} << 63));
  const double xc = detail::from_bits(clamped);  // a NaN is clamped too, and its result replaced at the end
  const double nd = detail::round_to_integer(xc * inv_ln2_128);
  const auto n = static_cast<std::int32_t>(nd);
  const double r = (xc - nd * ln2_128_hi) - nd * ln2_128_lo;  // the first difference is exact (Sterbenz)
  // e^r - 1 = r + r^2 (1/2 + r (1/6 + r (1/24 + r/120))), |r| <= ln2/256: the omitted r^6/720 < 2^-60 relative.
  const double p =
      r + r * r * (0.5 + r * (0x1.5555555555555p-3 + r * (0x1.5555555555555p-5 + r * 0x1.1111111111111p-7)));
  const double t_hi = detail::kExp2Hi[n & 127];
  const double t_lo = detail::kExp2Lo[n & 127];
  const double y = t_hi + (t_lo + t_hi * p);  // 2^(j/128) e^r, in [0.99, 2.01)
  const std::int32_t k = n >> 7;               // floor(n / 128)
  const std::int32_t k1 = k >> 1;              // 2^k = 2^k1 2^(k - k1), both factors normal for |k| <= 1077
  const double result = (y * detail::pow2(k1)) * detail::pow2(k - k1);
  // + 0 for any x but NaN (result >= 0, so the sum is result); + the quieted NaN for a NaN. No branch, no select of
  // doubles, so that the loads above need not be speculated.
  return result + detail::from_bits(is_nan ? (b | 0x0008000000000000ULL) : 0);
}

// Natural logarithm. Error < 1 ulp (measured maximum in docs/math.md). log(1) = +0; log(+-0) = -inf; log(x < 0) and
// log(NaN) = NaN; log(+inf) = +inf; subnormal arguments are exact-scaled first.
[[nodiscard]] constexpr double log(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  if (!(x > 0.0) || x == __builtin_inf()) {
    if (x == 0.0) return -__builtin_inf();
    return x < 0.0 ? __builtin_nan("") : x + x;  // NaN stays NaN; +inf stays +inf
  }
  int k = 0;
  if (x < DBL_MIN) {  // subnormal: scale into the normal range exactly
    x *= 0x1.0p54;
    k = -54;
  }
  std::uint64_t b = detail::bits_of(x);
  k += static_cast<int>(b >> 52) - 1023;
  b &= (std::uint64_t{1} << 52) - 1;  // the fraction bits of m in [1, 2)
  // m >= sqrt(2) (fraction bits above 0x6A09E667F3BCC): halve m, so that m is in [sqrt(2)/2, sqrt(2)).
  const bool halve = b > 0x6A09E667F3BCCULL;
  const double m = detail::from_bits(b | (halve ? 0x3FE0000000000000ULL : 0x3FF0000000000000ULL));
  k += halve ? 1 : 0;
  const double f = m - 1.0;  // exact (Sterbenz), in [-0.293, 0.415)
  const double s = f / (2.0 + f);
  const double z = s * s;
  // log(1 + f) = 2s + 2s R, R = z/3 + z^2/5 + ... + z^11/23 (z <= 0.0295: the omitted z^12/25 < 2^-64); with
  // 2s = f - s f this is f - s (f - 2R), whose leading f is exact.
  const double r =
      z * (0x1.5555555555555p-2 +
           z * (0x1.999999999999ap-3 +
                z * (0x1.2492492492492p-3 +
                     z * (0x1.c71c71c71c71cp-4 +
                          z * (0x1.745d1745d1746p-4 +
                               z * (0x1.3b13b13b13b14p-4 +
                                    z * (0x1.1111111111111p-4 +
                                         z * (0x1.e1e1e1e1e1e1ep-5 +
                                              z * (0x1.af286bca1af28p-5 +
                                                   z * (0x1.8618618618618p-5 + z * 0x1.642c8590b2164p-5))))))))));
  // k ln2 + log(1 + f) = (k ln2_hi + f) - (s (f - 2R) - k ln2_lo): the first sum is kept exactly as a double-double
  // (TwoSum), so the result is rounded once, after the small correction s (f - 2R) ~ f^2/2 is added.
  constexpr double ln2_hi = 0x1.62e42fee00000p-1;  // 32 bits: k ln2_hi is exact for |k| < 2^21
  constexpr double ln2_lo = 0x1.a39ef35793c76p-33;
  const double kd = static_cast<double>(k);
  double hi = 0.0;
  double lo = 0.0;
  detail::two_sum(kd * ln2_hi, f, hi, lo);
  return hi + (lo - (s * (f - 2.0 * r) - kd * ln2_lo));
}

// sqrt x, correctly rounded, for constant evaluation (std::sqrt is not constexpr before C++26; at run time
// std::sqrt is IEEE-754's correctly rounded square root on every platform, and this function gives the same
// bits). Newton's iteration from an exact power-of-2 scaling, then the nearest of three neighbours, chosen by the
// exact residual. x >= 0 or NaN; sqrt(-x) is NaN, sqrt(+-0) = +-0, sqrt(+inf) = +inf.
[[nodiscard]] constexpr double sqrt_constexpr(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  if (!(x > 0.0) || x == __builtin_inf()) return x < 0.0 ? __builtin_nan("") : x;
  // x = m 4^k with m in [1, 4): sqrt x = sqrt(m) 2^k.
  double m = x;
  double scale = 1.0;
  while (m >= 4.0) {
    m *= 0.25;
    scale *= 2.0;
  }
  while (m < 1.0) {
    m *= 4.0;
    scale *= 0.5;
  }
  double y = 1.5;
  for (int i = 0; i < 8; ++i) y = 0.5 * (y + m / y);  // quadratic convergence from within a factor 1.5
  // The nearest double to sqrt(m): of y - ulp, y, y + ulp, the one whose square is closest to m (exact residuals).
  double best = y;
  double best_residual = __builtin_inf();
  const double candidates[3] = {detail::from_bits(detail::bits_of(y) - 1), y,
                                detail::from_bits(detail::bits_of(y) + 1)};
  for (const double candidate : candidates) {
    double p = 0.0;
    double e = 0.0;
    detail::two_product(candidate, candidate, p, e);
    const double residual = detail::abs((p - m) + e);
    if (residual < best_residual) {
      best_residual = residual;
      best = candidate;
    }
  }
  return best * scale;  // exact: scale is a power of 2 and the result stays normal
}

// sin x and cos x together (one reduction). Error < 1 ulp for every finite x (measured maxima in docs/math.md),
// large arguments included (exact Payne-Hanek reduction above 2^20). sin(+-0) = +-0, cos(+-0) = 1; +-inf and NaN
// give NaN for both.
[[nodiscard]] inline SinCos sincos(double x) noexcept {
  EMBEVO_MATH_NO_CONTRACT
  const double ax = detail::abs(x);
  if (ax < 0x1.0p-27) return {x, 1.0};  // x - x^3/6 rounds to x, 1 - x^2/2 to 1
  if (!(ax < __builtin_inf())) return {x - x, x - x};  // NaN
  detail::Reduced r{ax, 0.0, 0};
  if (ax > 0x1.921fb54442d18p-1) r = ax <= 0x1.0p20 ? detail::reduce_cody_waite(ax) : detail::reduce_payne_hanek(ax);
  const SinCos v = detail::sincos_reduced(r.hi, r.lo);
  double s = v.sin;
  double c = v.cos;
  switch (r.quadrant) {
    case 1: s = v.cos; c = -v.sin; break;
    case 2: s = -v.sin; c = -v.cos; break;
    case 3: s = -v.cos; c = v.sin; break;
    default: break;
  }
  return {detail::signbit(x) ? -s : s, c};
}

// sin x (sincos(x).sin).
[[nodiscard]] inline double sin(double x) noexcept { return sincos(x).sin; }
// cos x (sincos(x).cos).
[[nodiscard]] inline double cos(double x) noexcept { return sincos(x).cos; }

// atan2(y, x), the angle of (x, y) in [-pi, pi]. Error < 1 ulp (measured maximum in docs/math.md). The special
// values of C Annex F: atan2(+-0, +0) = +-0, atan2(+-0, -0) = +-pi, atan2(+-0, x < 0) = +-pi, atan2(y != 0, +-0) =
// +-pi/2 by the sign of y, atan2(+-inf, +-inf) = +-pi/4 or +-3pi/4, atan2(finite y, -inf) = +-pi, (finite, +inf)
// = +-0; a NaN argument gives NaN.
[[nodiscard]] inline double atan2(double y, double x) noexcept {
  if (y != y || x != x) return x + y;
  return detail::copysign(detail::atan2_magnitudes(detail::abs(y), detail::abs(x), detail::signbit(x)), y);
}

}  // namespace embevo::math
