/* The machine's ceiling for a direct sum of the regularized kernel (Eq. 9): a plain C loop,
 * gcc -O3 -march=native -ffast-math (glibc's vectorised exp), same sizes as rust-vpm's
 * `vpm bench` direct rows. Prints interactions per second, one thread, median of 3. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void) {
    const int n = 10000, m = 10000;
    double *sx = malloc(8 * n), *sy = malloc(8 * n), *k = malloc(8 * n);
    double *tx = malloc(8 * m), *ty = malloc(8 * m), *u = calloc(m, 8), *v = calloc(m, 8);
    srand(1);
    for (int i = 0; i < n; i++) { sx[i] = rand() / (double)RAND_MAX; sy[i] = rand() / (double)RAND_MAX; k[i] = 0.1; }
    for (int i = 0; i < m; i++) { tx[i] = rand() / (double)RAND_MAX; ty[i] = rand() / (double)RAND_MAX; }
    const double a = 0.5 * n; /* 1/(2σ²) with σ = 1/√N */
    double rates[3];
    for (int rep = 0; rep < 3; rep++) {
        double t0 = now();
        for (int j = 0; j < n; j++) {
            const double xj = sx[j], yj = sy[j], kj = k[j];
            for (int i = 0; i < m; i++) {
                double dx = tx[i] - xj, dy = ty[i] - yj, r2 = dx * dx + dy * dy + 1e-300;
                double f = kj * (1.0 - exp(-fmin(a * r2, 700.0))) / r2;
                u[i] -= dy * f;
                v[i] += dx * f;
            }
        }
        rates[rep] = (double)n * m / (now() - t0);
    }
    qsort(rates, 3, sizeof rates[0], cmp);
    printf("C reference direct sum (velocity, 1 thread, N = M = 1e4): %.3e interactions/s (checksum %g)\n", rates[1], u[0] + v[0]);
    return 0;
}
