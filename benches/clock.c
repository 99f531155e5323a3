/* The core's effective clock, for turning the cycle counts of BENCHMARKS.md into time
 * on a machine whose VM hides the cycle counter: an integer add has one cycle of
 * latency on current x86-64 cores, so a chain of dependent adds runs at one add per
 * cycle and adds per second is cycles per second. Build and run: gcc -O1 -o /tmp/clock benches/clock.c && /tmp/clock */
#include <stdio.h>
#include <time.h>

int main(void) {
    const unsigned long adds = 2000000000UL;
    for (int round = 0; round < 3; round++) {
        struct timespec a, b;
        unsigned long x = 0;
        clock_gettime(CLOCK_MONOTONIC, &a);
        __asm__ volatile(
            "mov %1, %%rcx\n"
            "1:\n"
            "add $1, %0\n add $1, %0\n add $1, %0\n add $1, %0\n"
            "add $1, %0\n add $1, %0\n add $1, %0\n add $1, %0\n"
            "sub $8, %%rcx\n jnz 1b\n"
            : "+r"(x)
            : "r"(adds)
            : "rcx");
        clock_gettime(CLOCK_MONOTONIC, &b);
        double s = (double)(b.tv_sec - a.tv_sec) + (double)(b.tv_nsec - a.tv_nsec) * 1e-9;
        printf("%.2f GHz (%lu dependent adds in %.3f s)\n", (double)adds / s / 1e9, x, s);
    }
    return 0;
}
