/* The processor's f32 peak on one core: 12 independent chains of fused multiply-adds
 * (enough to cover the FMA latency on both pipes), 200 M iterations. The figure
 * BENCHMARKS.md divides the updates' GFLOP/s by. AVX-512 where the compiler is told the
 * processor has it, AVX2 + FMA otherwise:
 *
 *     gcc -O3 -march=native bench/fma_peak.c -o /tmp/fma_peak && /tmp/fma_peak
 */
#include <immintrin.h>
#include <stdio.h>
#include <time.h>

#ifdef __AVX512F__
typedef __m512 vec;
#define LANES 16
#define SET1 _mm512_set1_ps
#define FMADD _mm512_fmadd_ps
static float hsum(vec v) { return _mm512_reduce_add_ps(v); }
#else
typedef __m256 vec;
#define LANES 8
#define SET1 _mm256_set1_ps
#define FMADD _mm256_fmadd_ps
static float hsum(vec v) {
    float x[8];
    _mm256_storeu_ps(x, v);
    return x[0] + x[1] + x[2] + x[3] + x[4] + x[5] + x[6] + x[7];
}
#endif

int main(void) {
    vec acc[12];
    const vec b = SET1(1.0000001f), c = SET1(1e-7f);
    for (int i = 0; i < 12; i++) acc[i] = SET1((float)i);
    const long n = 200000000;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < n; i++)
        for (int j = 0; j < 12; j++) acc[j] = FMADD(acc[j], b, c);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) / 1e9;
    float keep = 0;
    for (int i = 0; i < 12; i++) keep += hsum(acc[i]);
    /* 12 chains x LANES lanes x 2 FLOP per FMA. */
    printf("%.1f GFLOP/s f32 on one core, %d-lane FMAs (checksum %g)\n",
           (double)n * 12 * LANES * 2 / s / 1e9, LANES, keep);
    return 0;
}
