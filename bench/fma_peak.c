/* The processor's f32 peak on one core: 12 independent chains of AVX-512 fused
 * multiply-adds (enough to cover the FMA latency on both pipes), 200 M iterations.
 * The figure BENCHMARKS.md divides the updates' GFLOP/s by.
 *
 *     gcc -O3 -mavx512f bench/fma_peak.c -o /tmp/fma_peak && /tmp/fma_peak
 *
 * (On a machine without AVX-512 use -mavx2 -mfma and the _mm256 forms: not written here.)
 */
#include <immintrin.h>
#include <stdio.h>
#include <time.h>

int main(void) {
    __m512 acc[12];
    const __m512 b = _mm512_set1_ps(1.0000001f), c = _mm512_set1_ps(1e-7f);
    for (int i = 0; i < 12; i++) acc[i] = _mm512_set1_ps((float)i);
    const long n = 200000000;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < n; i++)
        for (int j = 0; j < 12; j++) acc[j] = _mm512_fmadd_ps(acc[j], b, c);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) / 1e9;
    float keep = 0;
    for (int i = 0; i < 12; i++) keep += _mm512_reduce_add_ps(acc[i]);
    /* 12 chains x 16 lanes x 2 FLOP per FMA. */
    printf("%.1f GFLOP/s f32 on one core (checksum %g)\n", (double)n * 12 * 16 * 2 / s / 1e9, keep);
    return 0;
}
