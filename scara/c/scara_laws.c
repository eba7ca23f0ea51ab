/*
 * scara_laws.c: the control laws of scara/control/ in C99 (see scara_laws.h).
 *
 * Every function transliterates its numba counterpart operation for operation (the same sums in
 * the same order, the same work-buffer layout), so that, compiled without contraction of
 * multiply-adds (-ffp-contract=off) and without -ffast-math, the results agree with numba's to
 * round-off. The numba source each function follows is named above it.
 *
 * The timing function at the end is the only code that needs POSIX (<time.h>, clock_gettime).
 */
#define _POSIX_C_SOURCE 199309L

#include "scara_laws.h"

#include <math.h>
#include <stddef.h>
#include <time.h>

/* ----------------------------------------------------------------------------------------------
 * Finiteness of the inputs: the one check the C side makes.
 */

static int finite_array(const double *a, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(a[i])) {
            return 0;
        }
    }
    return 1;
}

static int finite_params(const scara_params *P)
{
    /* Field by field: the struct is 27 doubles, but reading it through one pointer would step
     * across members. */
    const double v[SCARA_N_PARAMS] = {
        P->a1, P->a2, P->l1, P->l2, P->l3, P->l4, P->g0, P->m_l1, P->m_l2, P->m_l3, P->m_l4,
        P->I_l1, P->I_l2, P->I_l3, P->I_l4, P->m_m1, P->m_m2, P->m_m3, P->m_m4,
        P->I_m1, P->I_m2, P->I_m3, P->I_m4, P->k_r1, P->k_r2, P->k_r3, P->k_r4,
    };
    return finite_array(v, SCARA_N_PARAMS);
}

/* 1 when t, dt, q, qd, ref, h, the n_gains gains, the model and the n_state state are all finite. */
static int inputs_finite(double t, double dt, const double *q, const double *qd, const double *ref,
                         const double *h, const double *gains, size_t n_gains, const scara_params *model,
                         const double *state, size_t n_state)
{
    return isfinite(t) && isfinite(dt) && finite_array(q, 4) && finite_array(qd, 4)
           && finite_array(ref, SCARA_REF_SIZE) && finite_array(h, SCARA_WRENCH_SIZE)
           && finite_array(gains, n_gains) && finite_params(model) && finite_array(state, n_state);
}

/* ----------------------------------------------------------------------------------------------
 * Shared kernels.
 */

/* scara.compiled.inverse_dynamics_into: tau = B(q) qdd + C(q, qd) qd + g(q), with work B, C, g. */
static void inverse_dynamics_into(const double *q, const double *qd, const double *qdd, const scara_params *P,
                                  double *B, double *C, double *g, double *tau)
{
    int i, j;
    scara_inertia(q, P, B);
    scara_coriolis(q, qd, P, C);
    scara_gravity(q, P, g);
    for (i = 0; i < 4; ++i) {
        double s = g[i];
        for (j = 0; j < 4; ++j) {
            s += B[4 * i + j] * qdd[j] + C[4 * i + j] * qd[j];
        }
        tau[i] = s;
    }
}

/* scara.smallmat.solve4: A x = b by Gaussian elimination with partial pivoting; work is 4 x 5.
 * Returns 0 when a pivot falls below rcond times the largest |A_ij|. */
static int solve4(const double *A, const double *b, double *x, double *work, double rcond)
{
    int i, j, c, r, p;
    double scale = 0.0;
    for (i = 0; i < 4; ++i) {
        for (j = 0; j < 4; ++j) {
            work[5 * i + j] = A[4 * i + j];
            if (fabs(A[4 * i + j]) > scale) {
                scale = fabs(A[4 * i + j]);
            }
        }
        work[5 * i + 4] = b[i];
    }
    if (scale == 0.0) {
        return 0;
    }
    for (c = 0; c < 4; ++c) {
        p = c;
        for (r = c + 1; r < 4; ++r) {
            if (fabs(work[5 * r + c]) > fabs(work[5 * p + c])) {
                p = r;
            }
        }
        if (fabs(work[5 * p + c]) <= rcond * scale) {
            return 0;
        }
        if (p != c) {
            for (j = c; j < 5; ++j) {
                double tmp = work[5 * c + j];
                work[5 * c + j] = work[5 * p + j];
                work[5 * p + j] = tmp;
            }
        }
        for (r = c + 1; r < 4; ++r) {
            double f = work[5 * r + c] / work[5 * c + c];
            for (j = c; j < 5; ++j) {
                work[5 * r + j] -= f * work[5 * c + j];
            }
        }
    }
    for (i = 3; i >= 0; --i) {
        double s = work[5 * i + 4];
        for (j = i + 1; j < 4; ++j) {
            s -= work[5 * i + j] * x[j];
        }
        x[i] = s / work[5 * i + i];
    }
    return 1;
}

/* Offsets of scara.control.task_space's slices of the scratch. */
enum {
    TW_B = 0, TW_C = 16, TW_JA = 32, TW_JAD = 48, TW_T = 64, TW_J = 80, TW_G = 104, TW_RHS = 108,
    TW_Y = 112, TW_SOLVE = 116, TW_X = 136, TW_XD = 140
};

/* scara.control.task_space.task_state: x = [x, y, z, phi] and xd = J_A qd into work[136:144]. */
static void task_state(const double *q, const double *qd, const scara_params *model, double *work)
{
    double *T = work + TW_T;
    double *JA = work + TW_JA;
    double *x = work + TW_X;
    double *xd = work + TW_XD;
    int i, j;
    scara_fkine(q, model, T);
    scara_analytic_jacobian(q, model, JA);
    x[0] = T[3];
    x[1] = T[7];
    x[2] = T[11];
    x[3] = q[0] + q[1] + q[3];
    for (i = 0; i < 4; ++i) {
        double s = 0.0;
        for (j = 0; j < 4; ++j) {
            s += JA[4 * i + j] * qd[j];
        }
        xd[i] = s;
    }
}

/* scara.control.task_space.contact_wrench_A: h_A = [f_e, mu_e,z] = -[h_0, h_1, h_2, h_5]. */
static double contact_wrench_A(const double *h, int i)
{
    return i == 3 ? -h[5] : -h[i];
}

/* scara.control.task_space.task_space_torque: tau = B J_A^-1 (a - Jdot_A qd) + C qd + g - J^T h.
 * SCARA_ERR_SINGULAR (tau NaN) when J_A is singular. */
static int task_space_torque(const double *q, const double *qd, const double *a, const double *h,
                             const scara_params *model, double *work, double *tau)
{
    double *JA = work + TW_JA;
    double *JAd = work + TW_JAD;
    double *J = work + TW_J;
    double *rhs = work + TW_RHS;
    double *y = work + TW_Y;
    int i, j, r;
    scara_analytic_jacobian(q, model, JA);
    scara_analytic_jacobian_dot(q, qd, model, JAd);
    for (i = 0; i < 4; ++i) {
        double s = a[i];
        for (j = 0; j < 4; ++j) {
            s -= JAd[4 * i + j] * qd[j];
        }
        rhs[i] = s;
    }
    if (!solve4(JA, rhs, y, work + TW_SOLVE, SCARA_TASK_RCOND)) {
        for (i = 0; i < 4; ++i) {
            tau[i] = NAN;
        }
        return SCARA_ERR_SINGULAR;
    }
    inverse_dynamics_into(q, qd, y, model, work + TW_B, work + TW_C, work + TW_G, tau);
    scara_jacobian(q, model, J);
    for (j = 0; j < 4; ++j) {
        double s = 0.0;
        for (r = 0; r < 6; ++r) {
            s += J[4 * r + j] * h[r];
        }
        tau[j] -= s;
    }
    return SCARA_OK;
}

/* ----------------------------------------------------------------------------------------------
 * Joint-space laws.
 */

/* scara.control.gravity_compensation.gravity_compensation_law */
int scara_gravity_compensation_law(double t, double dt, const double q[4], const double qd[4],
                                   const double ref[24], const double h[6], const double *gains,
                                   const scara_params *model, double *state, double *work, double tau[4])
{
    (void)work;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_GRAVITY_COMPENSATION_N_GAINS, model, state,
                       SCARA_GRAVITY_COMPENSATION_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    scara_gravity(q, model, tau);
    return SCARA_OK;
}

/* scara.control.pd_gravity.pd_gravity_law */
int scara_pd_gravity_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                         const double h[6], const double *gains, const scara_params *model, double *state,
                         double *work, double tau[4])
{
    double *g = work;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_PD_GRAVITY_N_GAINS, model, state,
                       SCARA_PD_GRAVITY_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    scara_gravity(q, model, g);
    for (i = 0; i < 4; ++i) {
        tau[i] = gains[i] * (ref[SCARA_REF_Q + i] - q[i]) + gains[4 + i] * (ref[SCARA_REF_QD + i] - qd[i]) + g[i];
    }
    return SCARA_OK;
}

/* scara.control.computed_torque.computed_torque_law */
int scara_computed_torque_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                              const double h[6], const double *gains, const scara_params *model, double *state,
                              double *work, double tau[4])
{
    double *a = work + 36;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_COMPUTED_TORQUE_N_GAINS, model, state,
                       SCARA_COMPUTED_TORQUE_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    for (i = 0; i < 4; ++i) {
        double e = ref[SCARA_REF_Q + i] - q[i];
        double ed = ref[SCARA_REF_QD + i] - qd[i];
        a[i] = ref[SCARA_REF_QDD + i] + gains[4 + i] * ed + gains[i] * e;
    }
    inverse_dynamics_into(q, qd, a, model, work, work + 16, work + 32, tau);
    return SCARA_OK;
}

/* scara.control.robust.robust_law */
int scara_robust_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                     const double h[6], const double *gains, const scara_params *model, double *state,
                     double *work, double tau[4])
{
    enum { G_KP = 0, G_KD = 4, G_RHO = 8, G_EPS = 9, G_DTQ = 10 };
    double *B = work;
    double *C = work + 16;
    double *g = work + 32;
    double *xi = work + 36;
    double *z = work + 44;
    double nz2 = 0.0, nz, rho, eps, scale;
    int i, j;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_ROBUST_N_GAINS, model, state, SCARA_ROBUST_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    for (i = 0; i < 4; ++i) {
        xi[i] = ref[SCARA_REF_Q + i] - q[i];
        xi[4 + i] = ref[SCARA_REF_QD + i] - qd[i];
    }
    for (i = 0; i < 4; ++i) {
        double s = 0.0;
        for (j = 0; j < 8; ++j) {
            s += gains[G_DTQ + 8 * i + j] * xi[j];
        }
        z[i] = s;
        nz2 += s * s;
    }
    nz = sqrt(nz2);
    rho = gains[G_RHO];
    eps = gains[G_EPS];
    scale = nz >= eps ? rho / nz : rho / eps;
    scara_inertia(q, model, B);
    scara_coriolis(q, qd, model, C);
    scara_gravity(q, model, g);
    for (i = 0; i < 4; ++i) {
        double y = ref[SCARA_REF_QDD + i] + gains[G_KD + i] * xi[4 + i] + gains[G_KP + i] * xi[i] + scale * z[i];
        tau[i] = B[5 * i] * y + C[5 * i] * qd[i] + g[i];
    }
    return SCARA_OK;
}

/* scara.control.adaptive: the shared body of adaptive_law_base and adaptive_law_full (_references,
 * the regressor, _apply); n parameters, regressor(q, qd, qd_r, qdd_r, model, Y). */
static void adaptive_step(double dt, const double *q, const double *qd, const double *ref, const double *gains,
                          const scara_params *model, double *state, double *work, double *tau, int n,
                          void (*regressor)(const double *, const double *, const double *, const double *,
                                            const scara_params *, double *))
{
    enum { G_KD = 0, G_LAMBDA = 4, G_KPI_INV = 8 };
    double *qd_r = work;
    double *qdd_r = work + 4;
    double *sigma = work + 8;
    double *Y = work + 12;
    int i, j;
    for (i = 0; i < 4; ++i) { /* _references */
        double lam = gains[G_LAMBDA + i];
        double e = ref[SCARA_REF_Q + i] - q[i];
        double ed = ref[SCARA_REF_QD + i] - qd[i];
        qd_r[i] = ref[SCARA_REF_QD + i] + lam * e;
        qdd_r[i] = ref[SCARA_REF_QDD + i] + lam * ed;
        sigma[i] = ed + lam * e;
    }
    regressor(q, qd, qd_r, qdd_r, model, Y);
    for (i = 0; i < 4; ++i) { /* _apply: the torque with the current estimate ... */
        double s = gains[G_KD + i] * sigma[i];
        for (j = 0; j < n; ++j) {
            s += Y[n * i + j] * state[j];
        }
        tau[i] = s;
    }
    for (j = 0; j < n; ++j) { /* ... then the explicit Euler step of pi_hat' = K_pi^-1 Y^T sigma */
        double s = 0.0;
        for (i = 0; i < 4; ++i) {
            s += Y[n * i + j] * sigma[i];
        }
        state[j] += dt * gains[G_KPI_INV + j] * s;
    }
}

/* scara.control.adaptive.adaptive_law_base */
int scara_adaptive_base_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4])
{
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_ADAPTIVE_BASE_N_GAINS, model, state,
                       SCARA_ADAPTIVE_BASE_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    adaptive_step(dt, q, qd, ref, gains, model, state, work, tau, SCARA_ADAPTIVE_BASE_N_STATE, scara_regressor_base);
    return SCARA_OK;
}

/* scara.control.adaptive.adaptive_law_full */
int scara_adaptive_full_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4])
{
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_ADAPTIVE_FULL_N_GAINS, model, state,
                       SCARA_ADAPTIVE_FULL_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    adaptive_step(dt, q, qd, ref, gains, model, state, work, tau, SCARA_ADAPTIVE_FULL_N_STATE, scara_regressor);
    return SCARA_OK;
}

/* ----------------------------------------------------------------------------------------------
 * Task-space laws (the inner core of scara.control.task_space).
 */

/* scara.control.operational_space.operational_space_law */
int scara_operational_space_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                                const double h[6], const double *gains, const scara_params *model, double *state,
                                double *work, double tau[4])
{
    double *x = work + TW_X;
    double *xd = work + TW_XD;
    double *a = work + SCARA_TASK_CORE_WORK;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_OPERATIONAL_SPACE_N_GAINS, model, state,
                       SCARA_OPERATIONAL_SPACE_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    if (!(fabs(sin(q[1])) >= SCARA_OPERATIONAL_SPACE_SINGULAR_SIN)) {
        for (i = 0; i < 4; ++i) {
            tau[i] = NAN;
        }
        return SCARA_ERR_SINGULAR;
    }
    task_state(q, qd, model, work);
    for (i = 0; i < 4; ++i) {
        a[i] = ref[SCARA_REF_XDD + i] + gains[4 + i] * (ref[SCARA_REF_XD + i] - xd[i])
               + gains[i] * (ref[SCARA_REF_X + i] - x[i]);
    }
    return task_space_torque(q, qd, a, h, model, work, tau);
}

/* scara.control.impedance.impedance_law */
int scara_impedance_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                        const double h[6], const double *gains, const scara_params *model, double *state,
                        double *work, double tau[4])
{
    double *x = work + TW_X;
    double *xd = work + TW_XD;
    double *a = work + SCARA_TASK_CORE_WORK;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_IMPEDANCE_N_GAINS, model, state,
                       SCARA_IMPEDANCE_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    task_state(q, qd, model, work);
    for (i = 0; i < 4; ++i) {
        double m = gains[i];
        double et = ref[SCARA_REF_X + i] - x[i];
        double edt = ref[SCARA_REF_XD + i] - xd[i];
        a[i] = ref[SCARA_REF_XDD + i] + (gains[4 + i] * edt + gains[8 + i] * et - contact_wrench_A(h, i)) / m;
    }
    return task_space_torque(q, qd, a, h, model, work, tau);
}

/* scara.control.force.position_loop_law */
int scara_position_loop_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4])
{
    double *x = work + TW_X;
    double *xd = work + TW_XD;
    double *a = work + SCARA_TASK_CORE_WORK;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_POSITION_LOOP_N_GAINS, model, state,
                       SCARA_POSITION_LOOP_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    task_state(q, qd, model, work);
    if (state[0] == 0.0) {
        for (i = 0; i < 4; ++i) {
            state[1 + i] = x[i];
        }
        state[0] = 1.0;
    }
    for (i = 0; i < 4; ++i) {
        double fd = i < 3 ? gains[20 + i] : 0.0;
        double ef = fd - contact_wrench_A(h, i);
        double xF = state[1 + i] + gains[12 + i] * ef;
        a[i] = (-gains[4 + i] * xd[i] + gains[8 + i] * (xF - x[i])) / gains[i];
        state[1 + i] += gains[16 + i] * ef * dt;
    }
    return task_space_torque(q, qd, a, h, model, work, tau);
}

/* scara.control.force.velocity_loop_law */
int scara_velocity_loop_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4])
{
    double *xd = work + TW_XD;
    double *a = work + SCARA_TASK_CORE_WORK;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_VELOCITY_LOOP_N_GAINS, model, state,
                       SCARA_VELOCITY_LOOP_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    task_state(q, qd, model, work);
    for (i = 0; i < 4; ++i) {
        double fd = i < 3 ? gains[16 + i] : 0.0;
        double xF = gains[12 + i] * (fd - contact_wrench_A(h, i));
        a[i] = (-gains[4 + i] * xd[i] + gains[8 + i] * xF) / gains[i];
    }
    return task_space_torque(q, qd, a, h, model, work, tau);
}

/* scara.control.parallel.parallel_law */
int scara_parallel_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                       const double h[6], const double *gains, const scara_params *model, double *state,
                       double *work, double tau[4])
{
    double *x = work + TW_X;
    double *xd = work + TW_XD;
    double *a = work + SCARA_TASK_CORE_WORK;
    double ff;
    int i;
    if (!inputs_finite(t, dt, q, qd, ref, h, gains, SCARA_PARALLEL_N_GAINS, model, state,
                       SCARA_PARALLEL_N_STATE)) {
        return SCARA_ERR_NOT_FINITE;
    }
    task_state(q, qd, model, work);
    ff = gains[23];
    for (i = 0; i < 4; ++i) {
        double fd = i < 3 ? gains[20 + i] : 0.0;
        double ef = fd - contact_wrench_A(h, i);
        double xF = state[i] + gains[12 + i] * ef;
        double et = ref[SCARA_REF_X + i] - x[i];
        a[i] = ff * ref[SCARA_REF_XDD + i]
               + (gains[4 + i] * (ff * ref[SCARA_REF_XD + i] - xd[i]) + gains[8 + i] * (et + xF)) / gains[i];
        state[i] += gains[16 + i] * ef * dt;
    }
    return task_space_torque(q, qd, a, h, model, work, tau);
}

/* ----------------------------------------------------------------------------------------------
 * Timing.
 */

int64_t scara_bench_clock_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + (int64_t)ts.tv_nsec;
}

int scara_bench_law(int (*law)(double, double, const double *, const double *, const double *, const double *,
                               const double *, const scara_params *, double *, double *, double *),
                    int64_t n_steps, int64_t n_rows, double dt, const double *t_rows, const double *q_rows,
                    const double *qd_rows, const double *ref_rows, const double *h_rows, const double *gains,
                    const scara_params *model, double *state, double *work, double tau[4], double *times_ns)
{
    int64_t k;
    for (k = 0; k < n_steps; ++k) {
        int64_t r = n_rows > 0 ? k % n_rows : 0;
        struct timespec t0, t1;
        int status = SCARA_OK;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        if (law != NULL) {
            status = law(t_rows[r], dt, q_rows + 4 * r, qd_rows + 4 * r, ref_rows + SCARA_REF_SIZE * r,
                         h_rows + SCARA_WRENCH_SIZE * r, gains, model, state, work, tau);
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        times_ns[k] = (double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec);
        if (status != SCARA_OK) {
            return status;
        }
    }
    return SCARA_OK;
}
