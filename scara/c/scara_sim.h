/* The closed loop in C: plant, RK4, environments and the engine of scara/sim/engine.py, step for step.
 *
 * One sample k (t_k = k dt), as scara.sim.simulate:
 *   1. measure q, qd; stop if not finite or |qd_i| > speed_limit_i;
 *   2. the pose x, xd of the measured state; the environment's wrench h; the law's torque tau;
 *   3. stop if the law failed or tau is not finite; saturate tau at the torque limits; log the sample;
 *   4. integrate the plant over [t_k, t_k + dt] with tau held, `substeps` classical RK4 steps of
 *        B(q) qdd = tau - C(q, qd) qd - g(q) - b qd - f_c tanh(qd / v_eps) + J(q)^T h(t, q, qd).
 *
 * Nothing allocates and nothing keeps state between calls: the caller gives every buffer (the law's
 * state and work, the log). Nothing is validated (sizes, signs, finiteness of the arguments): the Python
 * side (scara.sim.c_engine.simulate_c) checks its arguments; a C caller must do the same.
 */
#ifndef SCARA_SIM_H
#define SCARA_SIM_H

#include <stddef.h>

#include "scara_laws.h"
#include "scara_model.h"
#include "scara_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A control law, the signature of every scara_<name>_law of scara_laws.h. */
typedef int (*scara_law_fn)(double t, double dt, const double q[4], const double qd[4], const double ref[24],
                            const double h[6], const double *gains, const scara_params *model, double *state,
                            double *work, double tau[4]);

/* An environment: the wrench h (6) = [f, mu] (N, N m, base frame) it exerts on the end-effector at time t (s),
 * joint state q, qd (4) and end-effector pose x = [x, y, z, phi], rate xd (4); params of any length. */
typedef void (*scara_env_fn)(double t, const double q[4], const double qd[4], const double x[4], const double xd[4],
                             const double *params, double h[6]);

/* Free space: h = 0 (params unused). */
void scara_no_environment(double t, const double q[4], const double qd[4], const double x[4], const double xd[4],
                          const double *params, double h[6]);
/* The compliant plane of scara.sim.contact: params = [p0 (3), n (3), K_e, D_e] (m, unit normal, N/m, N s/m). */
void scara_plane_environment(double t, const double q[4], const double qd[4], const double x[4],
                             const double xd[4], const double *params, double h[6]);
/* A spring from a point: params = [p (3), K_s, f_max] (m, N/m, N), the force K_s (p - x) capped at f_max. */
void scara_point_spring(double t, const double q[4], const double qd[4], const double x[4], const double xd[4],
                        const double *params, double h[6]);
/* A potential field of Gaussians (scara.sim.fields): params = [D, n, (c_x, c_y, s, a) x n] (N s/m, -, m, m, m, J);
 * h = [-grad U(x, y) - D (xd, yd), 0, 0, 0, 0]. */
void scara_potential_environment(double t, const double q[4], const double qd[4], const double x[4],
                                 const double xd[4], const double *params, double h[6]);

/* The plant: what really moves. */
typedef struct scara_plant {
    const scara_params *params;        /* true parameters (payload included) */
    double viscous[4];                 /* b_i, N m s/rad (N s/m) */
    double coulomb[4];                 /* f_c,i, N m (N); 0 skips the tanh */
    double coulomb_speed;              /* v_eps, rad/s (m/s), > 0 */
    double torque_limit[4];            /* |tau_i| <= limit_i, N m (N); INFINITY for none */
    scara_env_fn environment;          /* NULL: free space (h = 0, nothing added) */
    const double *environment_params;  /* the environment's parameters (may be NULL with no environment) */
} scara_plant;

/* A controller: the law and its data (layouts of the law, scara_laws.h). */
typedef struct scara_controller {
    scara_law_fn law;
    const double *gains;
    const scara_params *model;         /* the parameters the law believes */
    double *state;                     /* n_state doubles, updated in place */
    size_t n_state;
    double *work;                      /* the law's scratch */
} scara_controller;

/* Where a run logs, row-major, n rows each; any pointer may be NULL (not logged). */
typedef struct scara_sim_log {
    double *q;      /* (n, 4) joint positions, rad and m */
    double *qd;     /* (n, 4) joint velocities */
    double *tau;    /* (n, 4) applied (saturated) torques, N m and N */
    double *x;      /* (n, 4) end-effector [x, y, z, phi] */
    double *h;      /* (n, 6) environment's wrench */
    double *state;  /* (n, n_state) the law's state after its call */
} scara_sim_log;

/* Why a run stopped (scara_simulate's `cause`); the status returned goes with it. */
#define SCARA_SIM_COMPLETE 0          /* every sample ran: SCARA_OK */
#define SCARA_SIM_STATE_NOT_FINITE 1  /* the measured q or qd was not finite: SCARA_ERR_DIVERGED */
#define SCARA_SIM_TOO_FAST 2          /* |qd_i| exceeded speed_limit_i: SCARA_ERR_DIVERGED */
#define SCARA_SIM_LAW_FAILED 3        /* the law returned a status other than SCARA_OK: that status */
#define SCARA_SIM_BAD_TORQUE 4        /* the law returned SCARA_OK with a non-finite torque: SCARA_ERR_NOT_FINITE */
#define SCARA_SIM_PLANT_INERTIA 5     /* the plant's B(q) lost positive definiteness: SCARA_ERR_INERTIA */

/* End-effector pose x = [x, y, z, phi] and rate xd = rows 0, 1, 2, 5 of J qd, as scara.compiled.pose_into;
 * J (6x4, row-major) is left holding the geometric Jacobian. */
void scara_pose_rate(const double q[4], const double qd[4], const scara_params *P, double J[24], double x[4],
                     double xd[4]);

/* The plant's joint accelerations qdd at (t, q, qd) under the held torque tau: SCARA_OK or SCARA_ERR_INERTIA. */
int scara_plant_acceleration(const scara_plant *plant, double t, const double q[4], const double qd[4],
                             const double tau[4], double qdd[4]);

/* Integrate the plant over [t, t + dt] with tau held, `substeps` (>= 1) classical RK4 steps, q and qd in place.
 * SCARA_OK, or SCARA_ERR_INERTIA (q, qd then hold the substeps done before). */
int scara_plant_advance(const scara_plant *plant, double t, double dt, int substeps, const double tau[4], double q[4],
                        double qd[4]);

/* Steps 1-3 of a sample at time t: measure (q, qd checked against speed_limit), pose x (4), wrench h (6), the
 * law's tau (4), saturated. Returns the status and sets *cause (SCARA_SIM_*; SCARA_SIM_COMPLETE when it ran). */
int scara_control_sample(const scara_controller *ctrl, const scara_plant *plant, double t, double dt,
                         const double q[4], const double qd[4], const double ref[24], const double speed_limit[4],
                         double x[4], double h[6], double tau[4], int *cause);

/* The whole run over the n reference rows ref (n x 24, row-major; sample k at t = k dt), from q0, qd0.
 * *samples: the rows logged (n when done; on a failure at sample k, k, or k + 1 when the plant's inertia failed
 * while integrating after sample k); *cause: SCARA_SIM_*. Returns SCARA_OK or the failure's status. */
int scara_simulate(const scara_controller *ctrl, const scara_plant *plant, const double *ref, size_t n, double dt,
                   int substeps, const double q0[4], const double qd0[4], const double speed_limit[4],
                   const scara_sim_log *log, size_t *samples, int *cause);

#ifdef __cplusplus
}
#endif

#endif /* SCARA_SIM_H */
