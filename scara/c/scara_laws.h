/*
 * scara_laws.h: every control law of the book as one C99 step function.
 *
 * Each law is the transliteration of the numba law of the same name in scara/control/ (the name
 * without "_law"): the same operations in the same order, so the torques (and the updated state)
 * agree with numba's to round-off. One signature for all of them, that of
 * scara.loop_interface.LAW_SIG:
 *
 *   int scara_<name>_law(t, dt, q, qd, ref, h, gains, model, state, work, tau)
 *
 *   t      s          sample time
 *   dt     s          controller sample period (integrators and estimates step by it)
 *   q      (4)        measured joint positions, rad and m (q = [theta1, theta2, d3, theta4])
 *   qd     (4)        measured joint velocities, rad/s and m/s
 *   ref    (24)       reference at this sample, laid out by the SCARA_REF_* offsets below
 *   h      (6)        measured wrench the environment exerts on the end-effector, base frame
 *                     [f_x, f_y, f_z, mu_x, mu_y, mu_z], N and N m (the textbook's h_e = -h)
 *   gains  (G)        the law's flat gains, SCARA_<NAME>_N_GAINS doubles (layout per law below)
 *   model  (27)       the parameters the controller believes (scara.ScaraParameters.as_array(); SCARA_N_PARAMS)
 *   state  (S)        the law's internal state, SCARA_<NAME>_N_STATE doubles, updated in place
 *   work   (W)        scratch, SCARA_<NAME>_N_WORK doubles, overwritten (same layout as numba's)
 *   tau    (4)        output: joint torques and the force of joint 3, N m and N
 *
 * Arrays are row-major double buffers; a buffer of length 0 may be NULL.
 *
 * Status (scara_status.h):
 *   SCARA_OK              tau written, state updated.
 *   SCARA_ERR_NOT_FINITE  one of t, dt, q, qd, ref (all 24), h, gains, model or state is NaN or
 *                         infinite; checked before anything else: tau, state and work are left
 *                         untouched.
 *   SCARA_ERR_SINGULAR    (task-space laws) the analytic Jacobian J_A is singular at q: tau is set to
 *                         NaN, as the numba law does (the engine then stops), and the state has had
 *                         this sample's update, again as in numba.
 *
 * Nothing else is validated here: not the sizes of the buffers, not the signs of the gains, not
 * whether the gains meet the discrete-time stability bounds. The Python side
 * (scara.control.c_laws.step and each family's Gains) checks those; a real-time caller must check
 * its gains once, before the loop.
 *
 * The library allocates nothing and keeps no global state: a law touches only its arguments.
 */
#ifndef SCARA_LAWS_H
#define SCARA_LAWS_H

#include <stdint.h>

#include "scara_model.h"
#include "scara_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Layout of a reference row (scara.loop_interface.REF_*): joint q_d, qd_d, qdd_d (rad, m and their
 * rates), then task x_d, xd_d, xdd_d for x = [x, y, z, phi] (m, rad and their rates). */
#define SCARA_REF_Q 0
#define SCARA_REF_QD 4
#define SCARA_REF_QDD 8
#define SCARA_REF_X 12
#define SCARA_REF_XD 16
#define SCARA_REF_XDD 20
#define SCARA_REF_SIZE 24
/* Length of the measured wrench h. */
#define SCARA_WRENCH_SIZE 6

/* Scratch of the task-space core (scara.control.task_space.CORE_WORK): B, C, J_A, Jdot_A, T (16
 * each), J (24), g, rhs, y (4 each), the solve's 4 x 5 and x, xd (4 each). */
#define SCARA_TASK_CORE_WORK 144
/* Pivot tolerance of the J_A solve (scara.control.task_space.RCOND): below it, SCARA_ERR_SINGULAR. */
#define SCARA_TASK_RCOND 1e-9
/* Smallest |sin(theta2)| at which operational_space runs (its SINGULAR_SIN). */
#define SCARA_OPERATIONAL_SPACE_SINGULAR_SIN 1e-3

/* ---------------------------------------------------------------------------------------------
 * gravity_compensation (scara.control.gravity_compensation): tau = g(q), the believed model.
 * No gains, no state, no scratch.
 */
#define SCARA_GRAVITY_COMPENSATION_N_GAINS 0
#define SCARA_GRAVITY_COMPENSATION_N_STATE 0
#define SCARA_GRAVITY_COMPENSATION_N_WORK 0
int scara_gravity_compensation_law(double t, double dt, const double q[4], const double qd[4],
                                   const double ref[24], const double h[6], const double *gains,
                                   const scara_params *model, double *state, double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * pd_gravity (scara.control.pd_gravity): PD with gravity compensation in joint space,
 *   tau = K_P (q_d - q) + K_D (qd_d - qd) + g(q).
 * gains = [K_P (4), K_D (4)]: N m/rad (N/m for joint 3) and N m s/rad (N s/m); book default
 *   K_P = (5600, 1100, 3400, 2.4), K_D = (560, 110, 340, 0.24).
 * No state. work = [g (4)].
 */
#define SCARA_PD_GRAVITY_N_GAINS 8
#define SCARA_PD_GRAVITY_N_STATE 0
#define SCARA_PD_GRAVITY_N_WORK 4
int scara_pd_gravity_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                         const double h[6], const double *gains, const scara_params *model, double *state,
                         double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * computed_torque (scara.control.computed_torque): inverse dynamics control in joint space,
 *   a = qdd_d + K_D (qd_d - qd) + K_P (q_d - q),   tau = B(q) a + C(q, qd) qd + g(q).
 * gains = [K_P (4), K_D (4)]: 1/s^2 and 1/s (error dynamics e'' + K_D e' + K_P e = 0); book default
 *   K_P = 400, K_D = 40 on every joint (double pole at -20 rad/s).
 * No state. work = [B (16, row-major), C (16), g (4), a (4)].
 */
#define SCARA_COMPUTED_TORQUE_N_GAINS 8
#define SCARA_COMPUTED_TORQUE_N_STATE 0
#define SCARA_COMPUTED_TORQUE_N_WORK 40
int scara_computed_torque_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                              const double h[6], const double *gains, const scara_params *model, double *state,
                              double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * operational_space (scara.control.operational_space): computed torque of the task coordinates
 * x = [x, y, z, phi],
 *   a = xdd_d + K_D (xd_d - xd) + K_P (x_d - x),
 *   tau = B J_A^-1 (a - Jdot_A qd) + C qd + g - J^T h.
 * gains = [K_P (4), K_D (4)]: 1/s^2 and 1/s per task axis; book default 400 and 40.
 * No state. work = [task core (SCARA_TASK_CORE_WORK), a (4)].
 * SCARA_ERR_SINGULAR (tau NaN) when |sin(theta2)| < SCARA_OPERATIONAL_SPACE_SINGULAR_SIN or J_A is
 * singular to SCARA_TASK_RCOND.
 */
#define SCARA_OPERATIONAL_SPACE_N_GAINS 8
#define SCARA_OPERATIONAL_SPACE_N_STATE 0
#define SCARA_OPERATIONAL_SPACE_N_WORK 148
int scara_operational_space_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                                const double h[6], const double *gains, const scara_params *model, double *state,
                                double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * robust (scara.control.robust): approximate (diagonal) inverse dynamics with the unit-vector term,
 *   xi = [q_d - q; qd_d - qd],  z = D^T Q xi,
 *   w = rho z / ||z|| if ||z|| >= epsilon, else (rho / epsilon) z,
 *   y = qdd_d + K_D (qd_d - qd) + K_P (q_d - q) + w,
 *   tau_i = B_ii(q) y_i + C_ii(q, qd) qd_i + g_i(q)   (only the diagonals of the model's B and C).
 * gains = [K_P (4, 1/s^2), K_D (4, 1/s), rho (rad/s^2, m/s^2), epsilon (units of z),
 *   D^T Q (4 x 8, row-major: rows 4..7 of the Lyapunov solution Q of H^T Q + Q H = -P)]; book
 *   default K_P = 100, K_D = 20, rho = 10, epsilon = 3e-3 (the Python side solves for Q).
 * No state. work = [B (16), C (16), g (4), xi (8), z (4)].
 */
#define SCARA_ROBUST_N_GAINS 42
#define SCARA_ROBUST_N_STATE 0
#define SCARA_ROBUST_N_WORK 48
int scara_robust_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                     const double h[6], const double *gains, const scara_params *model, double *state,
                     double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * adaptive_base, adaptive_full (scara.control.adaptive): the Slotine-Li adaptive law on the 8 base
 * parameters (regressor_base) or the report's 20 (regressor, Eq. 23), n = 8 or 20,
 *   e = q_d - q,  qd_r = qd_d + Lambda e,  qdd_r = qdd_d + Lambda (qd_d - qd),  sigma = (qd_d - qd) + Lambda e,
 *   tau = Y(q, qd, qd_r, qdd_r) pi_hat + K_D sigma,
 * then, after the torque, the explicit Euler step of pi_hat' = K_pi^-1 Y^T sigma:
 *   pi_hat += dt K_pi^-1 Y^T sigma.
 * gains = [K_D (4, N m s/rad, N s/m), Lambda (4, 1/s), diag(K_pi)^-1 (n; 0 freezes a parameter)];
 *   book default K_D = (400, 100, 400, 0.25), Lambda = 10, K_pi = 1e5 on every parameter.
 * state = pi_hat (n), SI units of the parameters (scara._generated.BASE_NAMES / PI_NAMES).
 * work = [qd_r (4), qdd_r (4), sigma (4), Y (4 x n, row-major)].
 */
#define SCARA_ADAPTIVE_BASE_N_GAINS 16
#define SCARA_ADAPTIVE_BASE_N_STATE 8
#define SCARA_ADAPTIVE_BASE_N_WORK 44
int scara_adaptive_base_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4]);
#define SCARA_ADAPTIVE_FULL_N_GAINS 28
#define SCARA_ADAPTIVE_FULL_N_STATE 20
#define SCARA_ADAPTIVE_FULL_N_WORK 92
int scara_adaptive_full_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * impedance (scara.control.impedance): impedance control, report Eqs. 10-11 corrected,
 *   a = xdd_d + M_d^-1 (K_D (xd_d - xd) + K_P (x_d - x) - h_A),   h_A = -[h_0, h_1, h_2, h_5],
 *   tau = B J_A^-1 (a - Jdot_A qd) + C qd + g - J^T h.
 * gains = [M_d (4, kg, kg m^2), K_D (4, N s/m, N m s/rad), K_P (4, N/m, N m/rad)] per task axis;
 *   book default M_d = 10, K_D = 150, K_P = 1000.
 * No state. work = [task core (SCARA_TASK_CORE_WORK), a (4)]. SCARA_ERR_SINGULAR as operational_space's
 * J_A test.
 */
#define SCARA_IMPEDANCE_N_GAINS 12
#define SCARA_IMPEDANCE_N_STATE 0
#define SCARA_IMPEDANCE_N_WORK 148
int scara_impedance_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                        const double h[6], const double *gains, const scara_params *model, double *state,
                        double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * position_loop (scara.control.force.position_loop_law): force control with an inner position loop
 * and a PI C_F = k_F + k_I / s,
 *   e_F = f_d - h_A (f_d = [f_d (3), 0]),  x_F = x_I + k_F e_F,
 *   a = M_d^-1 (-K_D xd + K_P (x_F - x)),  then  x_I += k_I e_F dt,
 *   tau = B J_A^-1 (a - Jdot_A qd) + C qd + g - J^T h.
 * On the first call (state[0] == 0) x_I starts at the measured pose x and state[0] becomes 1.
 * gains = [M_d (4, kg), K_D (4, N s/m), K_P (4, N/m), k_F (4, m/N), k_I (4, m/(N s)), f_d (3, N)];
 *   book default M_d = 10, K_D = 800, K_P = 16000, k_F = 6.7e-5, k_I = 2.4e-3, f_d = (0, 0, 40).
 * state = [started (0 or 1), x_I (4, m and rad)]. work = [task core, a (4)].
 */
#define SCARA_POSITION_LOOP_N_GAINS 23
#define SCARA_POSITION_LOOP_N_STATE 5
#define SCARA_POSITION_LOOP_N_WORK 148
int scara_position_loop_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * velocity_loop (scara.control.force.velocity_loop_law): force control with an inner velocity loop
 * and C_F = K_F,
 *   x_F = K_F (f_d - h_A),  a = M_d^-1 (-K_D xd + K_P x_F),
 *   tau = B J_A^-1 (a - Jdot_A qd) + C qd + g - J^T h.
 * gains = [M_d (4, kg), K_D (4, N s/m), K_P (4, N/m), K_F (4, m/N), f_d (3, N)]; book default
 *   M_d = 10, K_D = 800, K_P = 16000, K_F = 2e-4, f_d = (0, 0, 40).
 * No state. work = [task core, a (4)].
 */
#define SCARA_VELOCITY_LOOP_N_GAINS 19
#define SCARA_VELOCITY_LOOP_N_STATE 0
#define SCARA_VELOCITY_LOOP_N_WORK 148
int scara_velocity_loop_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * parallel (scara.control.parallel): parallel force/position control, report Eqs. 15-16,
 *   e_F = f_d - h_A,  x_F = x_I + k_F e_F,
 *   a = ff xdd_d + M_d^-1 (K_D (ff xd_d - xd) + K_P (x_d - x + x_F)),  then  x_I += k_I e_F dt,
 *   tau = B J_A^-1 (a - Jdot_A qd) + C qd + g - J^T h,
 * with ff = 1 to add the path's feedforward, 0 for the textbook law.
 * gains = [M_d, K_D, K_P, k_F, k_I (4 each, units as position_loop), f_d (3, N), ff (0 or 1)];
 *   book default as position_loop, ff = 0.
 * state = x_I (4, m and rad), starting at 0. work = [task core, a (4)].
 */
#define SCARA_PARALLEL_N_GAINS 24
#define SCARA_PARALLEL_N_STATE 4
#define SCARA_PARALLEL_N_WORK 148
int scara_parallel_law(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                       const double h[6], const double *gains, const scara_params *model, double *state,
                       double *work, double tau[4]);

/* ---------------------------------------------------------------------------------------------
 * Timing (benchmarks only; not needed by a controller).
 *
 * scara_bench_law calls law n_steps times, step k on row k % n_rows of the inputs (t_rows (n_rows),
 * q_rows, qd_rows (n_rows x 4), ref_rows (n_rows x 24), h_rows (n_rows x 6)), with gains, model, state
 * and work as the law takes them (the state evolves from call to call), and writes the wall time of
 * each call, read with clock_gettime(CLOCK_MONOTONIC) just before and just after it, to times_ns
 * (n_steps), ns. The last torque is left in tau. A NULL law times the empty interval between the two
 * clock reads (the timer's own cost, included in every other measurement). Returns SCARA_OK, or the
 * first status other than SCARA_OK a step returned (the run stops there).
 *
 * scara_bench_clock_ns returns CLOCK_MONOTONIC in ns, for timing a loop outside C with the same clock.
 */
int scara_bench_law(int (*law)(double, double, const double *, const double *, const double *, const double *,
                               const double *, const scara_params *, double *, double *, double *),
                    int64_t n_steps, int64_t n_rows, double dt, const double *t_rows, const double *q_rows,
                    const double *qd_rows, const double *ref_rows, const double *h_rows, const double *gains,
                    const scara_params *model, double *state, double *work, double tau[4], double *times_ns);
int64_t scara_bench_clock_ns(void);

#ifdef __cplusplus
}
#endif

#endif /* SCARA_LAWS_H */
