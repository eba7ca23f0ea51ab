/*
 * Timing loops of benchmarks/bench_c_model.py: each calls one function of the C model n times on states
 * that change every call (every joint steps by 1e-6 per call, so that nothing depending on q can be hoisted)
 * and returns a checksum that keeps the calls from being optimised away. Linked against
 * scara/c/build/libscara.so, so the calls go through the library as a C controller's would.
 * Not part of the library: the benchmark compiles it into a temporary shared object.
 */
#include "scara_model.h"

double bench_forward_dynamics(const double q[4], const double qd[4], const double tau[4], const scara_params *P,
                              long n)
{
    double x[4], qdd[4], total = 0.0;
    long k;
    int i;
    for (k = 0; k < n; ++k) {
        for (i = 0; i < 4; ++i) {
            x[i] = q[i] + 1e-6 * (double)k;
        }
        if (scara_forward_dynamics(x, qd, tau, P, qdd) == SCARA_OK) {
            total += qdd[0];
        }
    }
    return total;
}

double bench_inertia(const double q[4], const scara_params *P, long n)
{
    double x[4], B[16], total = 0.0;
    long k;
    int i;
    for (k = 0; k < n; ++k) {
        for (i = 0; i < 4; ++i) {
            x[i] = q[i] + 1e-6 * (double)k;
        }
        scara_inertia(x, P, B);
        total += B[1];
    }
    return total;
}

double bench_regressor(const double q[4], const double qd[4], const double qd_r[4], const double qdd_r[4],
                       const scara_params *P, long n)
{
    double x[4], Y[4 * SCARA_N_DYN], total = 0.0;
    long k;
    int i;
    for (k = 0; k < n; ++k) {
        for (i = 0; i < 4; ++i) {
            x[i] = q[i] + 1e-6 * (double)k;
        }
        scara_regressor(x, qd, qd_r, qdd_r, P, Y);
        total += Y[SCARA_N_DYN + 9];
    }
    return total;
}

double bench_regressor_base(const double q[4], const double qd[4], const double qd_r[4], const double qdd_r[4],
                            const scara_params *P, long n)
{
    double x[4], Y[4 * SCARA_N_BASE], total = 0.0;
    long k;
    int i;
    for (k = 0; k < n; ++k) {
        for (i = 0; i < 4; ++i) {
            x[i] = q[i] + 1e-6 * (double)k;
        }
        scara_regressor_base(x, qd, qd_r, qdd_r, P, Y);
        total += Y[0];
    }
    return total;
}
