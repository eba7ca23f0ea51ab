/* The closed loop in C (see scara_sim.h): each function mirrors its numba counterpart in scara/sim/ operation for
 * operation (same order of sums and products), so that the C run equals the numba engine's to rounding. */
#include "scara_sim.h"

#include <math.h>
#include <string.h>

void scara_no_environment(double t, const double q[4], const double qd[4], const double x[4], const double xd[4],
                          const double *params, double h[6])
{
    int i;
    (void)t; (void)q; (void)qd; (void)x; (void)xd; (void)params;
    for (i = 0; i < 6; ++i) {
        h[i] = 0.0;
    }
}

/* scara.sim.contact.plane_environment */
void scara_plane_environment(double t, const double q[4], const double qd[4], const double x[4],
                             const double xd[4], const double *params, double h[6])
{
    double delta = 0.0, rate = 0.0, f = 0.0;
    int i;
    (void)t; (void)q; (void)qd;
    for (i = 0; i < 3; ++i) {
        delta += (params[i] - x[i]) * params[3 + i];
        rate += xd[i] * params[3 + i];
    }
    if (delta > 0.0) {
        f = params[6] * delta - params[7] * rate;
        if (f < 0.0) {
            f = 0.0;
        }
    }
    for (i = 0; i < 3; ++i) {
        h[i] = f * params[3 + i];
        h[3 + i] = 0.0;
    }
}

/* scara.sim.contact.point_spring */
void scara_point_spring(double t, const double q[4], const double qd[4], const double x[4], const double xd[4],
                        const double *params, double h[6])
{
    double f0, f1, f2, norm, scale = 1.0;
    int i;
    (void)t; (void)q; (void)qd; (void)xd;
    f0 = params[3] * (params[0] - x[0]);
    f1 = params[3] * (params[1] - x[1]);
    f2 = params[3] * (params[2] - x[2]);
    norm = sqrt(f0 * f0 + f1 * f1 + f2 * f2);
    if (norm > params[4]) {
        scale = params[4] / norm;
    }
    h[0] = scale * f0;
    h[1] = scale * f1;
    h[2] = scale * f2;
    for (i = 3; i < 6; ++i) {
        h[i] = 0.0;
    }
}

/* scara.sim.fields.potential_environment with scara.potentials.field_gradient on F = params + 1 */
void scara_potential_environment(double t, const double q[4], const double qd[4], const double x[4],
                                 const double xd[4], const double *params, double h[6])
{
    const double *F = params + 1;
    double gx = 0.0, gy = 0.0;
    long i, n = (long)F[0];
    (void)t; (void)q; (void)qd;
    for (i = 0; i < n; ++i) {
        long b = 1 + 4 * i;
        double dx = x[0] - F[b];
        double dy = x[1] - F[b + 1];
        double s2 = F[b + 2] * F[b + 2];
        double e = F[b + 3] * exp(-(dx * dx + dy * dy) / (2.0 * s2)) / s2;
        gx -= e * dx;
        gy -= e * dy;
    }
    h[0] = -gx - params[0] * xd[0];
    h[1] = -gy - params[0] * xd[1];
    for (i = 2; i < 6; ++i) {
        h[i] = 0.0;
    }
}

/* scara.compiled.pose_into */
void scara_pose_rate(const double q[4], const double qd[4], const scara_params *P, double J[24], double x[4],
                     double xd[4])
{
    int i, j;
    scara_task_pose(q, P, x);
    scara_jacobian(q, P, J);
    for (i = 0; i < 4; ++i) {
        int r = i == 3 ? 5 : i;
        double s = 0.0;
        for (j = 0; j < 4; ++j) {
            s += J[4 * r + j] * qd[j];
        }
        xd[i] = s;
    }
}

/* One RK4 stage's right-hand side, as the engine's inner loop and scara.sim.step.add_wrench */
int scara_plant_acceleration(const scara_plant *plant, double t, const double q[4], const double qd[4],
                             const double tau[4], double qdd[4])
{
    double net[4];
    int i, j, r;
    for (i = 0; i < 4; ++i) {
        double v = tau[i] - plant->viscous[i] * qd[i];
        if (plant->coulomb[i] != 0.0) {
            v -= plant->coulomb[i] * tanh(qd[i] / plant->coulomb_speed);
        }
        net[i] = v;
    }
    if (plant->environment != NULL) {
        double J[24], x[4], xd[4], h[6];
        scara_pose_rate(q, qd, plant->params, J, x, xd);
        plant->environment(t, q, qd, x, xd, plant->environment_params, h);
        for (j = 0; j < 4; ++j) {
            double s = 0.0;
            for (r = 0; r < 6; ++r) {
                s += J[4 * r + j] * h[r];
            }
            net[j] += s;
        }
    }
    return scara_forward_dynamics(q, qd, net, plant->params, qdd) == SCARA_OK ? SCARA_OK : SCARA_ERR_INERTIA;
}

int scara_plant_advance(const scara_plant *plant, double t, double dt, int substeps, const double tau[4], double q[4],
                        double qd[4])
{
    double kq[4][4], kv[4][4], q1[4], qd1[4];
    double step = dt / (double)substeps;
    double half = 0.5 * step;
    double sixth = step / 6.0;
    int s, stage, i;
    for (s = 0; s < substeps; ++s) {
        double ts = t + (double)s * step;
        for (stage = 0; stage < 4; ++stage) {
            double c = stage == 0 ? 0.0 : (stage < 3 ? half : step);
            for (i = 0; i < 4; ++i) {
                if (stage == 0) {
                    q1[i] = q[i];
                    qd1[i] = qd[i];
                } else {
                    q1[i] = q[i] + c * kq[stage - 1][i];
                    qd1[i] = qd[i] + c * kv[stage - 1][i];
                }
                kq[stage][i] = qd1[i];
            }
            if (scara_plant_acceleration(plant, ts + c, q1, qd1, tau, kv[stage]) != SCARA_OK) {
                return SCARA_ERR_INERTIA;
            }
        }
        for (i = 0; i < 4; ++i) {
            q[i] += sixth * (kq[0][i] + 2.0 * kq[1][i] + 2.0 * kq[2][i] + kq[3][i]);
            qd[i] += sixth * (kv[0][i] + 2.0 * kv[1][i] + 2.0 * kv[2][i] + kv[3][i]);
        }
    }
    return SCARA_OK;
}

int scara_control_sample(const scara_controller *ctrl, const scara_plant *plant, double t, double dt,
                         const double q[4], const double qd[4], const double ref[24], const double speed_limit[4],
                         double x[4], double h[6], double tau[4], int *cause)
{
    double qm[4], qdm[4], J[24], xd[4];
    int i, status;
    for (i = 0; i < 4; ++i) {
        if (!(isfinite(q[i]) && isfinite(qd[i]))) {
            *cause = SCARA_SIM_STATE_NOT_FINITE;
            return SCARA_ERR_DIVERGED;
        }
        if (fabs(qd[i]) > speed_limit[i]) {
            *cause = SCARA_SIM_TOO_FAST;
            return SCARA_ERR_DIVERGED;
        }
        qm[i] = q[i];
        qdm[i] = qd[i];
    }
    scara_pose_rate(q, qd, plant->params, J, x, xd);
    if (plant->environment != NULL) {
        plant->environment(t, qm, qdm, x, xd, plant->environment_params, h);
    } else {
        for (i = 0; i < 6; ++i) {
            h[i] = 0.0;
        }
    }
    status = ctrl->law(t, dt, qm, qdm, ref, h, ctrl->gains, ctrl->model, ctrl->state, ctrl->work, tau);
    if (status != SCARA_OK) {
        *cause = SCARA_SIM_LAW_FAILED;
        return status;
    }
    for (i = 0; i < 4; ++i) {
        if (!isfinite(tau[i])) {
            *cause = SCARA_SIM_BAD_TORQUE;
            return SCARA_ERR_NOT_FINITE;
        }
    }
    for (i = 0; i < 4; ++i) {
        if (tau[i] > plant->torque_limit[i]) {
            tau[i] = plant->torque_limit[i];
        } else if (tau[i] < -plant->torque_limit[i]) {
            tau[i] = -plant->torque_limit[i];
        }
    }
    *cause = SCARA_SIM_COMPLETE;
    return SCARA_OK;
}

static void log_sample(const scara_sim_log *log, size_t k, const double q[4], const double qd[4],
                       const double tau[4], const double x[4], const double h[6], const double *state, size_t n_state)
{
    if (log == NULL) {
        return;
    }
    if (log->q != NULL) {
        memcpy(log->q + 4 * k, q, 4 * sizeof(double));
    }
    if (log->qd != NULL) {
        memcpy(log->qd + 4 * k, qd, 4 * sizeof(double));
    }
    if (log->tau != NULL) {
        memcpy(log->tau + 4 * k, tau, 4 * sizeof(double));
    }
    if (log->x != NULL) {
        memcpy(log->x + 4 * k, x, 4 * sizeof(double));
    }
    if (log->h != NULL) {
        memcpy(log->h + 6 * k, h, 6 * sizeof(double));
    }
    if (log->state != NULL && n_state > 0) {
        memcpy(log->state + n_state * k, state, n_state * sizeof(double));
    }
}

int scara_simulate(const scara_controller *ctrl, const scara_plant *plant, const double *ref, size_t n, double dt,
                   int substeps, const double q0[4], const double qd0[4], const double speed_limit[4],
                   const scara_sim_log *log, size_t *samples, int *cause)
{
    double q[4], qd[4], x[4], h[6], tau[4];
    size_t k;
    int status;
    memcpy(q, q0, sizeof q);
    memcpy(qd, qd0, sizeof qd);
    memset(tau, 0, sizeof tau);
    *cause = SCARA_SIM_COMPLETE;
    for (k = 0; k < n; ++k) {
        double t = (double)k * dt;
        status = scara_control_sample(ctrl, plant, t, dt, q, qd, ref + 24 * k, speed_limit, x, h, tau, cause);
        if (status != SCARA_OK) {
            *samples = k;
            return status;
        }
        log_sample(log, k, q, qd, tau, x, h, ctrl->state, ctrl->n_state);
        if (k == n - 1) {
            break;
        }
        if (scara_plant_advance(plant, t, dt, substeps, tau, q, qd) != SCARA_OK) {
            *cause = SCARA_SIM_PLANT_INERTIA;
            *samples = k + 1;
            return SCARA_ERR_INERTIA;
        }
    }
    *samples = n;
    return SCARA_OK;
}
