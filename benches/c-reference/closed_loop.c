/*
 * A plain-C reference of the library closed loop (issue #16): the paper's Section IV-A scenario at
 * h = 1 ms, the same algorithm as `model::closed_loop::run` / the bare loop of benches/closed_loop.rs,
 * operation for operation, so that the results agree to the last bit where the compiler keeps the
 * order (built with -ffp-contract=off: no fused multiply-adds, like rustc).
 *
 *   plant (eq. 1):   Θ̇ = W(φ, θ)·Ω,  Ω̇ = I⁻¹·(−Ω × (I·Ω) + M + D), classical RK4, ceil(h / h_max)
 *                    equal substeps, M and D held over the step (zero-order hold);
 *   USDE (eqs. 5, 9): x₂ᶠ, τᶠ discretised exactly for a held input, α = e^(−Ts/k), Ĝ = (x₂ − x₂ᶠ)/k_d − τᶠ
 *                    with the matched gain k_d = Ts/(1 − α) (src/model/paper/usde.rs);
 *   surface (18):    s = ė + μ·e;
 *   DHRL (13):       ṡ* = −k1·tanh(a·s) − k2·s·cosh(b·s) (odd form, see src/model/paper/reaching_law.rs);
 *   law (20):        τ = ẍ₁ᵈ − μ·ė − Ĝ + ṡ*(s) − k3·s (in the gain units), M = I*·W⁻¹·τ;
 *   command:         x₁ᵈ = [10°·sin 0.3t, 10°·cos 0.3t, 40°] with closed-form derivatives;
 *   disturbance:     D = [1 + 0.5·cos 2t, 1 + 0.4·sin t, 1 + cos 1.6t] N·m.
 *
 * 3×3 products are evaluated column by column as nalgebra does (y = A₀·x₀; y += A₁·x₁; y += A₂·x₂;
 * a matrix product column by column of that), the inverse of I by nalgebra's cofactor formula. The
 * libm functions are glibc's, the ones Rust's std calls: sin, cos, tanh, cosh, exp, expm1.
 */
#include <math.h>
#include <stddef.h>

#include "closed_loop.h"

/* Section IV-A and Table 1 (src/model/paper/defaults.rs), written the same way so that the
 * constants round identically. */
#define PI_ 3.14159265358979323846
#define DEG (PI_ / 180.0)
static const double INERTIA_NOMINAL[3] = {0.23, 0.21, 0.39};   /* I* [kg·m²] */
static const double INERTIA_UNCERTAINTY[3] = {0.032, -0.032, 0.096}; /* ΔI [kg·m²] */
static const double A_DHRL = 3.0, B_DHRL = 0.1;                /* a, b of eq. (13) */
static const double K1[3] = {2.5, 2.5, 4.0}, K2[3] = {2.0, 2.0, 3.0}; /* k1_i, k2_i of eq. (13) */
static const double K3[3] = {1.0, 1.0, 1.5};                   /* k3_i of eq. (20) */
static const double MU[3] = {2.0, 2.0, 2.0};                   /* μ_i of eq. (18) */
static const double K_USDE = 0.05;                             /* k of eq. (5) [s] */
static const double STEP = 1e-3;                               /* h and h_max [s] */
static const double DEG_PER_RAD = 180.0 / PI_;
/* |θ| beyond which W(φ, θ) of eq. (1) is not evaluated (kinematics::THETA_LIMIT). */
static const double THETA_LIMIT = 89.0 * PI_ / 180.0;

/* Per axis offset + amplitude·sin(ω·t + phase); an axis with amplitude 0 is the constant offset. */
static const double CMD_OFFSET[3] = {0.0, 0.0, 40.0 * DEG};
static const double CMD_AMPLITUDE[3] = {10.0 * DEG, 10.0 * DEG, 0.0};
static const double CMD_OMEGA[3] = {0.3, 0.3, 0.0};
static const double CMD_PHASE[3] = {0.0, PI_ / 2.0, 0.0};
static const double D_OFFSET[3] = {1.0, 1.0, 1.0};
static const double D_AMPLITUDE[3] = {0.5, 0.4, 1.0};
static const double D_OMEGA[3] = {2.0, 1.0, 1.6};
static const double D_PHASE[3] = {PI_ / 2.0, 0.0, PI_ / 2.0};

typedef double vec3[3];
typedef double mat3[3][3]; /* row-major: m[row][col] */

/* y = A·x, column by column (nalgebra's gemv). */
static void mat_vec(const mat3 a, const vec3 x, vec3 y) {
    double y0 = a[0][0] * x[0], y1 = a[1][0] * x[0], y2 = a[2][0] * x[0];
    y0 = a[0][1] * x[1] + y0;
    y1 = a[1][1] * x[1] + y1;
    y2 = a[2][1] * x[1] + y2;
    y[0] = a[0][2] * x[2] + y0;
    y[1] = a[1][2] * x[2] + y1;
    y[2] = a[2][2] * x[2] + y2;
}

/* C = A·B, each column of C as A·(column of B). */
static void mat_mul(const mat3 a, const mat3 b, mat3 c) {
    for (int j = 0; j < 3; j++) {
        vec3 col = {b[0][j], b[1][j], b[2][j]}, out;
        mat_vec(a, col, out);
        c[0][j] = out[0];
        c[1][j] = out[1];
        c[2][j] = out[2];
    }
}

/* The inverse of a 3×3 matrix by cofactors (nalgebra's try_inverse); 0 if singular. */
static int inverse(const mat3 m, mat3 inv) {
    double m11 = m[0][0], m12 = m[0][1], m13 = m[0][2];
    double m21 = m[1][0], m22 = m[1][1], m23 = m[1][2];
    double m31 = m[2][0], m32 = m[2][1], m33 = m[2][2];
    double minor_m12_m23 = m22 * m33 - m32 * m23;
    double minor_m11_m23 = m21 * m33 - m31 * m23;
    double minor_m11_m22 = m21 * m32 - m31 * m22;
    double det = m11 * minor_m12_m23 - m12 * minor_m11_m23 + m13 * minor_m11_m22;
    if (det == 0.0) return 0;
    inv[0][0] = minor_m12_m23 / det;
    inv[0][1] = (m13 * m32 - m33 * m12) / det;
    inv[0][2] = (m12 * m23 - m22 * m13) / det;
    inv[1][0] = -minor_m11_m23 / det;
    inv[1][1] = (m11 * m33 - m31 * m13) / det;
    inv[1][2] = (m13 * m21 - m23 * m11) / det;
    inv[2][0] = minor_m11_m22 / det;
    inv[2][1] = (m12 * m31 - m32 * m11) / det;
    inv[2][2] = (m11 * m22 - m21 * m12) / det;
    return 1;
}

static void diagonal(const double d[3], mat3 m) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) m[i][j] = i == j ? d[i] : 0.0;
}

static int all_finite(const vec3 v) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* Assumption 1 / the gimbal-lock guard: |θ| < 89° and finite (kinematics::cos_theta_ok). */
static int cos_theta_ok(double theta) { return isfinite(theta) && fabs(theta) < THETA_LIMIT; }

/* W(φ, θ) of eq. (1) from (sin φ, cos φ), (sin θ, cos θ): Euler rates Θ̇ = W·Ω. */
static void w_from(double sphi, double cphi, double stheta, double ctheta, mat3 w) {
    double ttheta = stheta / ctheta;
    w[0][0] = 1.0, w[0][1] = sphi * ttheta, w[0][2] = cphi * ttheta;
    w[1][0] = 0.0, w[1][1] = cphi, w[1][2] = -sphi;
    w[2][0] = 0.0, w[2][1] = sphi / ctheta, w[2][2] = cphi / ctheta;
}

/* W⁻¹(φ, θ): Euler rates to body rates, for M = I*·W⁻¹·τ. */
static void w_inv_from(double sphi, double cphi, double stheta, double ctheta, mat3 w) {
    w[0][0] = 1.0, w[0][1] = 0.0, w[0][2] = -stheta;
    w[1][0] = 0.0, w[1][1] = cphi, w[1][2] = sphi * ctheta;
    w[2][0] = 0.0, w[2][1] = -sphi, w[2][2] = cphi * ctheta;
}

/* ---- the plant of eq. (1) ---- */

typedef struct {
    mat3 inertia, inertia_inv;
    double max_substep;
    vec3 att, omega; /* Θ = [φ, θ, ψ], Ω = [p, q, r] */
} plant;

/* The right-hand side of eq. (1) at (att, omega) for the total torque M + D. */
static int derivative(const plant *p, const vec3 att, const vec3 omega, const vec3 torque, vec3 d_att,
                      vec3 d_omega) {
    if (!cos_theta_ok(att[1])) return QR_PLANT_ERROR;
    mat3 w;
    w_from(sin(att[0]), cos(att[0]), sin(att[1]), cos(att[1]), w);
    mat_vec(w, omega, d_att);
    vec3 io, rhs;
    mat_vec(p->inertia, omega, io);
    /* −Ω × (I·Ω) + torque */
    rhs[0] = -(omega[1] * io[2] - omega[2] * io[1]) + torque[0];
    rhs[1] = -(omega[2] * io[0] - omega[0] * io[2]) + torque[1];
    rhs[2] = -(omega[0] * io[1] - omega[1] * io[0]) + torque[2];
    mat_vec(p->inertia_inv, rhs, d_omega);
    return 0;
}

/* One classical RK4 substep of length dt. */
static int rk4(const plant *p, vec3 att, vec3 omega, const vec3 torque, double dt) {
    vec3 ka[4], ko[4], a, o;
    const double frac[3] = {dt / 2.0, dt / 2.0, dt};
    if (derivative(p, att, omega, torque, ka[0], ko[0])) return QR_PLANT_ERROR;
    for (int k = 1; k < 4; k++) {
        for (int i = 0; i < 3; i++) {
            a[i] = att[i] + ka[k - 1][i] * frac[k - 1];
            o[i] = omega[i] + ko[k - 1][i] * frac[k - 1];
        }
        if (derivative(p, a, o, torque, ka[k], ko[k])) return QR_PLANT_ERROR;
    }
    const double sixth = dt / 6.0;
    for (int i = 0; i < 3; i++) {
        att[i] = att[i] + (ka[0][i] + 2.0 * ka[1][i] + 2.0 * ka[2][i] + ka[3][i]) * sixth;
        omega[i] = omega[i] + (ko[0][i] + 2.0 * ko[1][i] + 2.0 * ko[2][i] + ko[3][i]) * sixth;
    }
    return 0;
}

/* Advances the plant exactly to t + h with M and D held: ceil(h / h_max) equal substeps. The
 * state is left unchanged on error. */
static int plant_step(plant *p, double h, const vec3 m, const vec3 d) {
    if (!(isfinite(h) && h > 0.0)) return QR_PLANT_ERROR;
    double n = fmax(ceil(h / p->max_substep), 1.0);
    if (n > 100000.0) return QR_PLANT_ERROR; /* plant::MAX_SUBSTEPS */
    if (!all_finite(m) || !all_finite(d)) return QR_PLANT_ERROR;
    vec3 torque = {m[0] + d[0], m[1] + d[1], m[2] + d[2]};
    unsigned substeps = (unsigned)n;
    double dt = h / (double)substeps;
    vec3 att = {p->att[0], p->att[1], p->att[2]}, omega = {p->omega[0], p->omega[1], p->omega[2]};
    for (unsigned k = 0; k < substeps; k++)
        if (rk4(p, att, omega, torque, dt)) return QR_PLANT_ERROR;
    if (!all_finite(att) || !all_finite(omega) || !cos_theta_ok(att[1])) return QR_PLANT_ERROR;
    for (int i = 0; i < 3; i++) p->att[i] = att[i], p->omega[i] = omega[i];
    return 0;
}

/* ---- the USDE-SMC controller, eqs. (5), (9), (13), (18), (20) ---- */

typedef struct {
    mat3 inertia_nominal;
    double units; /* 1 (gains act on rad) or 180/π (on deg) */
    vec3 x2f, tau_f; /* USDE filter states of eq. (5) */
    double k_d;      /* matched gain k_d of the last update (k before any) */
    double memo_ts, alpha, one_minus_alpha; /* e^(−Ts/k) of the last Ts */
} controller;

/* Eqs. (18), (9), (13), (20) and M = I*·W⁻¹·τ at one sample; the USDE states are not touched. */
static int control(const controller *c, const vec3 att, const vec3 omega, const qr_command *cmd, qr_control *out) {
    if (!all_finite(att) || !all_finite(omega) || !all_finite(cmd->x_d) || !all_finite(cmd->x_d_dot) ||
        !all_finite(cmd->x_d_ddot))
        return QR_CONTROL_ERROR;
    if (!cos_theta_ok(att[1])) return QR_CONTROL_ERROR;
    double sphi = sin(att[0]), cphi = cos(att[0]), stheta = sin(att[1]), ctheta = cos(att[1]);
    mat3 w, w_inv, iw;
    w_from(sphi, cphi, stheta, ctheta, w);
    mat_vec(w, omega, out->x2);
    vec3 e_dot;
    for (int i = 0; i < 3; i++) {
        out->e[i] = att[i] - cmd->x_d[i];
        e_dot[i] = out->x2[i] - cmd->x_d_dot[i];
        out->g_hat[i] = (out->x2[i] - c->x2f[i]) / c->k_d - c->tau_f[i]; /* eq. (9) */
    }
    const double u = c->units;
    for (int i = 0; i < 3; i++) {
        double mu = MU[i];
        out->s[i] = e_dot[i] + mu * out->e[i]; /* eq. (18) */
        double s_c = u * out->s[i];
        double reach = -K1[i] * tanh(A_DHRL * s_c) - K2[i] * s_c * cosh(B_DHRL * s_c); /* eq. (13) */
        double tau_c = u * (cmd->x_d_ddot[i] - mu * e_dot[i] - out->g_hat[i]) + reach - K3[i] * s_c;
        out->tau[i] = tau_c / u; /* eq. (20) */
    }
    w_inv_from(sphi, cphi, stheta, ctheta, w_inv);
    mat_mul(c->inertia_nominal, w_inv, iw);
    mat_vec(iw, out->tau, out->m);
    return 0;
}

/* Advances both USDE filters (5) over one sample of length ts with this sample's x₂ and τ. */
static int usde_update(controller *c, const vec3 x2, const vec3 tau, double ts) {
    if (!(isfinite(ts) && ts > 0.0)) return QR_CONTROL_ERROR;
    if (c->memo_ts != ts) {
        c->memo_ts = ts;
        c->alpha = exp(-ts / K_USDE);
        c->one_minus_alpha = -expm1(-ts / K_USDE);
    }
    for (int i = 0; i < 3; i++) {
        c->x2f[i] = c->x2f[i] * c->alpha + x2[i] * c->one_minus_alpha;
        c->tau_f[i] = c->tau_f[i] * c->alpha + tau[i] * c->one_minus_alpha;
    }
    c->k_d = ts / c->one_minus_alpha;
    return 0;
}

/* ---- the signals of Section IV-A ---- */

/* x₁ᵈ, ẋ₁ᵈ, ẍ₁ᵈ at t (reference::command_at). */
static void command_at(double t, qr_command *cmd) {
    for (int i = 0; i < 3; i++) {
        if (CMD_AMPLITUDE[i] == 0.0) {
            cmd->x_d[i] = CMD_OFFSET[i], cmd->x_d_dot[i] = 0.0, cmd->x_d_ddot[i] = 0.0;
            continue;
        }
        double a = CMD_AMPLITUDE[i], w = CMD_OMEGA[i], arg = w * t + CMD_PHASE[i];
        double s = sin(arg), c = cos(arg);
        cmd->x_d[i] = CMD_OFFSET[i] + a * s;
        cmd->x_d_dot[i] = a * w * c;
        cmd->x_d_ddot[i] = -a * w * w * s;
    }
}

/* D(t) [N·m]. */
static void disturbance_at(double t, vec3 d) {
    for (int i = 0; i < 3; i++) d[i] = D_OFFSET[i] + D_AMPLITUDE[i] * sin(D_OMEGA[i] * t + D_PHASE[i]);
}

/* ---- the loop ---- */

int qr_closed_loop(int deg_units, size_t n_steps, qr_sample *trace, double *sum_m_x) {
    plant p;
    vec3 inertia_true;
    for (int i = 0; i < 3; i++) inertia_true[i] = INERTIA_NOMINAL[i] + INERTIA_UNCERTAINTY[i];
    diagonal(inertia_true, p.inertia);
    if (!inverse(p.inertia, p.inertia_inv)) return QR_PLANT_ERROR;
    p.max_substep = STEP;
    /* Θ(0) = (5, 5, 35)°, Ω(0) = 0 */
    p.att[0] = 5.0 * (PI_ / 180.0), p.att[1] = 5.0 * (PI_ / 180.0), p.att[2] = 35.0 * (PI_ / 180.0);
    p.omega[0] = p.omega[1] = p.omega[2] = 0.0;

    controller c;
    diagonal(INERTIA_NOMINAL, c.inertia_nominal);
    c.units = deg_units ? DEG_PER_RAD : 1.0;
    /* x₂ᶠ(0) = x₂(0) = W(Θ(0))·Ω(0), τᶠ(0) = 0, k_d = k before the first update. */
    mat3 w0;
    w_from(sin(p.att[0]), cos(p.att[0]), sin(p.att[1]), cos(p.att[1]), w0);
    mat_vec(w0, p.omega, c.x2f);
    c.tau_f[0] = c.tau_f[1] = c.tau_f[2] = 0.0;
    c.k_d = K_USDE;
    c.memo_ts = NAN;

    double acc = 0.0;
    for (size_t n = 0; n < n_steps; n++) {
        double t = (double)n * STEP; /* t_n = n·h, never accumulated */
        qr_command cmd;
        qr_control out;
        command_at(t, &cmd);
        if (control(&c, p.att, p.omega, &cmd, &out)) return QR_CONTROL_ERROR;
        vec3 d;
        disturbance_at(t, d);
        if (trace) {
            qr_sample *s = &trace[n];
            s->t = t;
            for (int i = 0; i < 3; i++) s->attitude[i] = p.att[i], s->omega[i] = p.omega[i], s->d[i] = d[i];
            s->command = cmd;
            s->control = out;
        }
        if (plant_step(&p, STEP, out.m, d)) return QR_PLANT_ERROR;
        if (usde_update(&c, out.x2, out.tau, STEP)) return QR_CONTROL_ERROR;
        acc += out.m[0];
    }
    if (sum_m_x) *sum_m_x = acc;
    return 0;
}
