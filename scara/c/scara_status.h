/*
 * Status codes of the SCARA C library (model, control laws, simulation).
 *
 * Functions that can fail return an int, one of these codes; pure evaluations that cannot fail
 * return void. On SCARA_ERR_NOT_FINITE a function leaves its outputs untouched: it checks its
 * inputs before it writes anything.
 */
#ifndef SCARA_STATUS_H
#define SCARA_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

#define SCARA_OK 0              /* result written */
#define SCARA_ERR_NOT_FINITE 1  /* an input was NaN or infinite: outputs untouched */
#define SCARA_ERR_INERTIA 2     /* B(q) not positive definite (Cholesky failed) */
#define SCARA_ERR_SINGULAR 3    /* a Jacobian the law inverts is singular */
#define SCARA_ERR_DIVERGED 4    /* a simulation stopped: state not finite or beyond the speed limit */

#ifdef __cplusplus
}
#endif

#endif /* SCARA_STATUS_H */
