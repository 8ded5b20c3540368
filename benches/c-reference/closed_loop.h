/* The C reference of the library closed loop (closed_loop.c): its one entry point and the record
 * of one sample, laid out as `#[repr(C)]` structs in src/lib.rs. */
#ifndef QR_CLOSED_LOOP_H
#define QR_CLOSED_LOOP_H

#include <stddef.h>

/* qr_closed_loop's results: 0 is success. */
#define QR_PLANT_ERROR 1
#define QR_CONTROL_ERROR 2

/* Attitude command x₁ᵈ with its first two derivatives [rad, rad/s, rad/s²]. */
typedef struct {
    double x_d[3], x_d_dot[3], x_d_ddot[3];
} qr_command;

/* What the control law computes at one sample (SI), as smc::ControlOutput. */
typedef struct {
    double m[3], tau[3], s[3], e[3], g_hat[3], x2[3];
} qr_control;

/* One sample of the loop: t, the plant state at t, the command, the control and D(t). */
typedef struct {
    double t;
    double attitude[3], omega[3];
    qr_command command;
    qr_control control;
    double d[3];
} qr_sample;

/* Runs the Section IV-A scenario for n_steps samples of 1 ms with the gains acting on errors in rad
 * (deg_units = 0) or deg (1). Writes one sample per step into trace (if not NULL) and the sum of M_x
 * over the samples into *sum_m_x (if not NULL). Returns 0, or QR_PLANT_ERROR / QR_CONTROL_ERROR. */
int qr_closed_loop(int deg_units, size_t n_steps, qr_sample *trace, double *sum_m_x);

#endif
