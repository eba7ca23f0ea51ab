/* A 1 kHz real-time loop: computed torque against the generated plant, woken by absolute deadlines.
 *
 * Usage: rt_loop [seconds [payload_kg]]   (default 3 s, 4 kg: the book's unknown payload at the tip)
 *
 * Every period the loop sleeps until its next absolute deadline (clock_nanosleep on CLOCK_MONOTONIC with
 * TIMER_ABSTIME, so a late wake-up does not shift the later ones), then runs one sample of the closed loop of
 * scara_sim.h: measure, computed torque (scara_computed_torque_law, the book's gains K_P = 400 1/s^2 and
 * K_D = 40 1/s), saturation; then it advances the simulated robot (the generated model with the payload the
 * law does not know) by one RK4 step. A real controller would read its encoders and write its drives instead.
 *
 * The reference is a quintic rest-to-rest move in joint space over the whole run, from q_a to q_b:
 *   q_d(t) = q_a + (q_b - q_a) s(u),  s(u) = 10 u^3 - 15 u^4 + 6 u^5,  u = t / T.
 *
 * It prints one "name value..." line per result: the wake-up jitter |actual - nominal| (median, p99, max, us),
 * the control sample's and the plant step's times (median, max, us), the deadlines missed (a sample still running
 * at the next deadline) and the tracking: max |q_d - q| per joint over the run and the final q (%.17g, so that
 * a test can compare them with the Python engine's run of the same experiment).
 *
 * It runs at normal priority (no SCHED_FIFO, no mlockall: they need privileges); on a shared machine the jitter
 * is the scheduler's, not the loop's.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../scara_sim.h"

#define PERIOD_NS 1000000L

static const double Q_A[4] = {0.0, 0.5, 0.0, 0.0};
static const double Q_B[4] = {0.8, 1.5, 0.1, 0.5};

static void reference(double t, double T, double ref[24])
{
    double u = t / T;
    double s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    double ds = 30.0 * u * u * (1.0 - 2.0 * u + u * u) / T;
    double dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u * u) / (T * T);
    int i;
    memset(ref, 0, 24 * sizeof(double));
    for (i = 0; i < 4; ++i) {
        double d = Q_B[i] - Q_A[i];
        ref[SCARA_REF_Q + i] = Q_A[i] + d * s;
        ref[SCARA_REF_QD + i] = d * ds;
        ref[SCARA_REF_QDD + i] = d * dds;
    }
}

static long long ns_between(const struct timespec *a, const struct timespec *b)
{
    return (long long)(b->tv_sec - a->tv_sec) * 1000000000LL + (long long)(b->tv_nsec - a->tv_nsec);
}

static void add_ns(struct timespec *t, long ns)
{
    t->tv_nsec += ns;
    while (t->tv_nsec >= 1000000000L) {
        t->tv_nsec -= 1000000000L;
        t->tv_sec += 1;
    }
}

static int compare_ll(const void *a, const void *b)
{
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

/* median, p99 and max of v (n), sorted in place, in us */
static void print_stats(const char *name, long long *v, size_t n)
{
    size_t p99 = (size_t)ceil(0.99 * (double)n) - 1;
    qsort(v, n, sizeof *v, compare_ll);
    printf("%s_us %.3f %.3f %.3f\n", name, 1e-3 * (double)(n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2),
           1e-3 * (double)v[p99], 1e-3 * (double)v[n - 1]);
}

static scara_params book_params(void)
{
    /* the book's robot, scara.ScaraParameters() */
    scara_params P = {0.5, 0.5, 0.25, 0.25, 0.1, 0.05, 9.81, 15.0, 10.0, 3.0, 1.0, 0.35, 0.22, 0.005, 0.002,
                      5.0, 3.0, 1.5, 1.0, 0.0003, 0.0001, 2e-05, 1e-05, 50.0, 50.0, 314.1592653589793, 20.0};
    return P;
}

int main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 3.0;
    double payload = argc > 2 ? atof(argv[2]) : 4.0;
    double dt = 1e-9 * (double)PERIOD_NS;
    size_t n = (size_t)floor(seconds / dt + 0.5) + 1, k;
    scara_params model = book_params(), truth = book_params();
    double gains[SCARA_COMPUTED_TORQUE_N_GAINS] = {400.0, 400.0, 400.0, 400.0, 40.0, 40.0, 40.0, 40.0};
    double work[SCARA_COMPUTED_TORQUE_N_WORK], state[1] = {0.0};
    double q[4], qd[4] = {0.0, 0.0, 0.0, 0.0}, x[4], h[6], tau[4], ref[24], err[4] = {0.0, 0.0, 0.0, 0.0};
    double speed_limit[4] = {50.0, 50.0, 10.0, 50.0};
    scara_plant plant;
    scara_controller ctrl;
    long long *jitter, *control, *advance;
    long missed = 0;
    struct timespec next, woke, done, stepped;
    int cause = 0, status = SCARA_OK, i;

    if (!(seconds >= 2 * dt && seconds <= 3600.0) || !(payload >= 0.0 && payload <= 100.0)) {
        fprintf(stderr, "usage: rt_loop [seconds in [0.002, 3600] [payload_kg in [0, 100]]]\n");
        return 2;
    }
    truth.m_l4 += payload;
    memset(&plant, 0, sizeof plant);
    plant.params = &truth;
    plant.coulomb_speed = 0.05;
    for (i = 0; i < 4; ++i) {
        plant.torque_limit[i] = INFINITY;
    }
    ctrl.law = scara_computed_torque_law;
    ctrl.gains = gains;
    ctrl.model = &model;
    ctrl.state = state;
    ctrl.n_state = 0;
    ctrl.work = work;
    memcpy(q, Q_A, sizeof q);
    jitter = malloc(n * sizeof *jitter);
    control = malloc(n * sizeof *control);
    advance = malloc(n * sizeof *advance);
    if (jitter == NULL || control == NULL || advance == NULL) {
        fprintf(stderr, "rt_loop: out of memory for %zu samples\n", n);
        return 1;
    }
    clock_gettime(CLOCK_MONOTONIC, &next);
    add_ns(&next, PERIOD_NS);
    for (k = 0; k < n; ++k) {
        double t = (double)k * dt;
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) != 0) {
        }
        clock_gettime(CLOCK_MONOTONIC, &woke);
        reference(t, seconds, ref);
        status = scara_control_sample(&ctrl, &plant, t, dt, q, qd, ref, speed_limit, x, h, tau, &cause);
        clock_gettime(CLOCK_MONOTONIC, &done);
        if (status != SCARA_OK) {
            fprintf(stderr, "rt_loop: stopped at t = %.3f s, status %d, cause %d\n", t, status, cause);
            break;
        }
        for (i = 0; i < 4; ++i) {
            double e = fabs(ref[SCARA_REF_Q + i] - q[i]);
            err[i] = e > err[i] ? e : err[i];
        }
        if (k + 1 < n && (status = scara_plant_advance(&plant, t, dt, 1, tau, q, qd)) != SCARA_OK) {
            fprintf(stderr, "rt_loop: plant failed at t = %.3f s, status %d\n", t, status);
            break;
        }
        clock_gettime(CLOCK_MONOTONIC, &stepped);
        jitter[k] = llabs(ns_between(&next, &woke));
        control[k] = ns_between(&woke, &done);
        advance[k] = ns_between(&done, &stepped);
        add_ns(&next, PERIOD_NS);
        if (ns_between(&next, &stepped) > 0) {
            ++missed;
        }
    }
    printf("rt_loop computed_torque period_us %.3f seconds %.17g payload_kg %.17g\n", 1e-3 * PERIOD_NS, seconds,
           payload);
    printf("samples %zu\n", k);
    printf("missed_deadlines %ld\n", missed);
    if (k > 0) {
        print_stats("jitter_median_p99_max", jitter, k);
        print_stats("control_step_median_p99_max", control, k);
        print_stats("plant_step_median_p99_max", advance, k);
    }
    printf("max_abs_error %.17g %.17g %.17g %.17g\n", err[0], err[1], err[2], err[3]);
    printf("final_q %.17g %.17g %.17g %.17g\n", q[0], q[1], q[2], q[3]);
    free(jitter);
    free(control);
    free(advance);
    return status == SCARA_OK ? 0 : 1;
}
