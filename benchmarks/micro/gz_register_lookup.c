/* Issue 9, a route measured and not taken: the GZ table looked up from vector registers.
 *
 *   gcc -O3 -march=native -DBUCKETS=60 gz_register_lookup.c -o lookup -lm && ./lookup
 *   (BUCKETS = 60, the benchmark's table of 61 points, or 30, or 16)
 *
 * An RK4 free decay x'' + d1*x' + d2*|x'|*x' + R(x) = 0 of 8 vectors of 8 lanes (one tile of
 * 64 trajectories), every stage in registers as the polynomial kernel does, with R either
 *   quintic:  c1*x + c3*x^3 + c5*x^5
 *   GZ:       sign(x) * (e0 + e1*u + e2*u^2 + e3*u^3),  w = |x|*B/a_n,  b = min(floor(w), B-1),
 *             u = w - b, e_k of bucket b fetched by vpermt2pd (two-table permutes, 16 doubles
 *             each) and masked blends on the index bits, NaN beyond the last angle;
 * that is, the lookup of rollcore::model::gz::GzView::moment for a uniform table, without
 * the kept cubics or any branch. The run restarts every 2000 steps (as the benchmark's 1e5 x
 * 2000 sweep) so that the states never decay to subnormals.
 */
#include <immintrin.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <time.h>

#ifndef BUCKETS
#define BUCKETS 60
#endif
#define TABLE (((BUCKETS + 15) / 16) * 16) /* entries per coefficient, whole pairs of vectors */
#define VECTORS 8

static double table[4][TABLE] __attribute__((aligned(64)));
static __m512d inv_width, last_bucket, max_angle, c1, c3, c5, d1, d2;

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static inline __m512d quintic(__m512d x) {
    __m512d x2 = _mm512_mul_pd(x, x);
    __m512d p = _mm512_fmadd_pd(_mm512_fmadd_pd(c5, x2, c3), x2, c1);
    return _mm512_mul_pd(p, x);
}

/* One coefficient of bucket i (8 lanes) from a table of TABLE doubles. */
static inline __m512d fetch(const double *t, __m512i i, __mmask8 bit4, __mmask8 bit5) {
    __m512d a = _mm512_permutex2var_pd(_mm512_load_pd(t), i, _mm512_load_pd(t + 8));
    if (TABLE == 16) return a;
    __m512d b = _mm512_permutex2var_pd(_mm512_load_pd(t + 16), i, _mm512_load_pd(t + 24));
    a = _mm512_mask_blend_pd(bit4, a, b);
    if (TABLE == 32) return a;
    __m512d c = _mm512_permutex2var_pd(_mm512_load_pd(t + 32), i, _mm512_load_pd(t + 40));
    __m512d d = _mm512_permutex2var_pd(_mm512_load_pd(t + 48), i, _mm512_load_pd(t + 56));
    return _mm512_mask_blend_pd(bit5, a, _mm512_mask_blend_pd(bit4, c, d));
}

static inline __m512d gz(__m512d x) {
    __m512d ax = _mm512_abs_pd(x);
    __m512d w = _mm512_mul_pd(ax, inv_width);
    __m512d b = _mm512_min_pd(_mm512_roundscale_pd(w, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC),
                              last_bucket);
    __m512d u = _mm512_sub_pd(w, b);
    __m512i i = _mm512_cvttpd_epi64(b);
    __mmask8 bit4 = _mm512_test_epi64_mask(i, _mm512_set1_epi64(16));
    __mmask8 bit5 = _mm512_test_epi64_mask(i, _mm512_set1_epi64(32));
    __m512d e0 = fetch(table[0], i, bit4, bit5), e1 = fetch(table[1], i, bit4, bit5);
    __m512d e2 = fetch(table[2], i, bit4, bit5), e3 = fetch(table[3], i, bit4, bit5);
    __m512d g = _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_fmadd_pd(e3, u, e2), u, e1), u, e0);
    __m512i sign = _mm512_and_si512(_mm512_castpd_si512(x), _mm512_set1_epi64(INT64_MIN));
    g = _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(g), sign));
    __mmask8 inside = _mm512_cmp_pd_mask(ax, max_angle, _CMP_LE_OQ);
    return _mm512_mask_blend_pd(inside, _mm512_set1_pd(NAN), g);
}

#define ACCELERATION(R, x, v)                                                                  \
    _mm512_sub_pd(_mm512_setzero_pd(),                                                         \
                  _mm512_add_pd(_mm512_fmadd_pd(d1, v, _mm512_mul_pd(_mm512_mul_pd(d2,        \
                                _mm512_abs_pd(v)), v)), R(x)))

/* Two vectors a, b at a time, so that two independent chains interleave. */
#define STEP(R)                                                                                \
    for (int j = 0; j < VECTORS; j += 2) {                                                     \
        __m512d xa = X[j], va = V[j], xb = X[j + 1], vb = V[j + 1];                            \
        __m512d k1a = ACCELERATION(R, xa, va), k1b = ACCELERATION(R, xb, vb);                  \
        __m512d x1a = _mm512_fmadd_pd(half, va, xa), v1a = _mm512_fmadd_pd(half, k1a, va);     \
        __m512d x1b = _mm512_fmadd_pd(half, vb, xb), v1b = _mm512_fmadd_pd(half, k1b, vb);     \
        __m512d k2a = ACCELERATION(R, x1a, v1a), k2b = ACCELERATION(R, x1b, v1b);              \
        __m512d x2a = _mm512_fmadd_pd(half, v1a, xa), v2a = _mm512_fmadd_pd(half, k2a, va);    \
        __m512d x2b = _mm512_fmadd_pd(half, v1b, xb), v2b = _mm512_fmadd_pd(half, k2b, vb);    \
        __m512d k3a = ACCELERATION(R, x2a, v2a), k3b = ACCELERATION(R, x2b, v2b);              \
        __m512d x3a = _mm512_fmadd_pd(h, v2a, xa), v3a = _mm512_fmadd_pd(h, k3a, va);          \
        __m512d x3b = _mm512_fmadd_pd(h, v2b, xb), v3b = _mm512_fmadd_pd(h, k3b, vb);          \
        __m512d k4a = ACCELERATION(R, x3a, v3a), k4b = ACCELERATION(R, x3b, v3b);              \
        X[j] = _mm512_fmadd_pd(sixth, _mm512_add_pd(_mm512_add_pd(va, v3a),                    \
                               _mm512_mul_pd(two, _mm512_add_pd(v1a, v2a))), xa);              \
        V[j] = _mm512_fmadd_pd(sixth, _mm512_add_pd(_mm512_add_pd(k1a, k4a),                   \
                               _mm512_mul_pd(two, _mm512_add_pd(k2a, k3a))), va);              \
        X[j + 1] = _mm512_fmadd_pd(sixth, _mm512_add_pd(_mm512_add_pd(vb, v3b),                \
                                   _mm512_mul_pd(two, _mm512_add_pd(v1b, v2b))), xb);          \
        V[j + 1] = _mm512_fmadd_pd(sixth, _mm512_add_pd(_mm512_add_pd(k1b, k4b),               \
                                   _mm512_mul_pd(two, _mm512_add_pd(k2b, k3b))), vb);          \
        M[j] = _mm512_max_pd(M[j], _mm512_abs_pd(X[j]));                                       \
        M[j + 1] = _mm512_max_pd(M[j + 1], _mm512_abs_pd(X[j + 1]));                           \
    }

#define RUN(NAME, R)                                                                           \
    __attribute__((noinline)) static double NAME(int steps, int seed) {                        \
        __m512d X[VECTORS], V[VECTORS], M[VECTORS];                                            \
        __m512d h = _mm512_set1_pd(0.05), half = _mm512_set1_pd(0.025);                        \
        __m512d sixth = _mm512_set1_pd(0.05 / 6), two = _mm512_set1_pd(2);                    \
        for (int j = 0; j < VECTORS; j++) {                                                    \
            X[j] = _mm512_set1_pd(0.3 + 0.02 * j + 1e-6 * seed);                               \
            V[j] = M[j] = _mm512_setzero_pd();                                                 \
        }                                                                                      \
        for (int s = 0; s < steps; s++) { STEP(R) }                                            \
        double r = 0;                                                                          \
        for (int j = 0; j < VECTORS; j++)                                                      \
            r += _mm512_reduce_add_pd(X[j]) + _mm512_reduce_add_pd(M[j]);                      \
        return r;                                                                              \
    }
RUN(run_quintic, quintic)
RUN(run_gz, gz)

int main(void) {
    for (int c = 0; c < 4; c++)
        for (int k = 0; k < TABLE; k++) table[c][k] = 0.01 * (k + 1) * (c + 1);
    inv_width = _mm512_set1_pd(BUCKETS / 1.5708);
    last_bucket = _mm512_set1_pd(BUCKETS - 1);
    max_angle = _mm512_set1_pd(1.5708);
    c1 = _mm512_set1_pd(1.0), c3 = _mm512_set1_pd(-0.5), c5 = _mm512_set1_pd(0.01);
    d1 = _mm512_set1_pd(0.05), d2 = _mm512_set1_pd(0.1);
    const int steps = 2000, runs = 1000;
    double sink = 0;
    printf("%d buckets: ns per trajectory-step (64 lanes x %d steps x %d runs)\n", BUCKETS,
           steps, runs);
    for (int round = 0; round < 7; round++) {
        double t0 = now();
        for (int r = 0; r < runs; r++) sink += run_quintic(steps, r);
        double t1 = now();
        for (int r = 0; r < runs; r++) sink += run_gz(steps, r);
        double t2 = now();
        double per = 1e9 / (64.0 * steps * runs);
        printf("quintic %.3f  gz %.3f  ratio %.3f\n", (t1 - t0) * per, (t2 - t1) * per,
               (t1 - t0) / (t2 - t1));
    }
    printf("(checksum %g)\n", sink);
    return 0;
}
