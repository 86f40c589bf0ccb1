/*
 * motiontree's compiled 1 kHz path (motiontree/runtime/compiled/__init__.py).
 *
 * Each function is a transcription of the reference Python, operation for operation and
 * in the same order, built with -ffp-contract=off (no fused multiply-adds) and without
 * fast-math: the results are the reference's bit for bit. MuJoCo and numpy's BLAS/LAPACK
 * are called through the addresses the Python side found (native.py), the very functions
 * the reference calls. The kernels use no Python API: native.py loads the library with
 * ctypes (importing it gives an empty module, for tools that import every module).
 *
 *   mt_mg_step        MotionGenerator.step (the ordinary step)
 *   mt_sup_period     Supervisor._period (ordinary periods; SPECIAL before any change)
 *   mt_periods        whole control periods: sensors, supervisor, impedance law, MuJoCo's
 *                     split step, truth statistics, signal filters, torque log
 *   mt_gemv ...       numpy's dot / matmul / linalg.inv as numpy calls the BLAS
 *
 * The array layouts are the Python side's (layout.py); mt_layout() lets it check them.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stddef.h>

typedef int64_t i64;
typedef void (*mm_fn)(const void *, void *);
typedef void (*jac_fn)(const void *, const void *, double *, double *, int);
typedef void (*solve_fn)(const void *, void *, double *, const double *, int);
typedef void (*quat3_fn)(double *, const double *, const double *);
typedef void (*gemv_fn)(int, int, i64, i64, double, const double *, i64, const double *, i64,
                        double, double *, i64);
typedef void (*gemm_fn)(int, int, int, i64, i64, i64, double, const double *, i64,
                        const double *, i64, double, double *, i64);
typedef void (*gesv_fn)(const i64 *, const i64 *, double *, const i64 *, i64 *, double *,
                        const i64 *, i64 *);

enum { ROW_MAJOR = 101, COL_MAJOR = 102, NO_TRANS = 111, TRANS = 112 };
enum { OK = 0, SPECIAL = 1, LINALG = 2 };

/* MG state, MG output, config */
enum { MG_P = 0, MG_Q = 3, MG_V = 7, MG_W = 10, MG_T = 13, MG_T0 = 14, MG_STEPS = 15,
       MG_DT = 16, MG_SIZE = 17 };
enum { OUT_P = 0, OUT_Q = 3, OUT_V = 7, OUT_W = 10, OUT_CMD = 13, OUT_T = 19, OUT_SIZE = 20 };
enum { CFG_K = 0, CFG_KAPPA = 3, CFG_CF = 6, CFG_CT = 9, CFG_FW = 12, CFG_TARGET = 15,
       CFG_QT = 18, CFG_FMAX = 22, CFG_B = 23, CFG_TMAX = 24, CFG_BR = 25, CFG_INVM = 26,
       CFG_INVI = 27, CFG_AMAX = 28, CFG_VMAX = 29, CFG_ALPHAMAX = 30, CFG_OMEGAMAX = 31,
       CFG_NF = 32, CFG_NT = 33, CFG_TERMS = 34 };
/* supervisor state, limits, a sample */
enum { SS_STEPS = 0, SS_DT = 1, SS_LAST_T = 2, SS_LAST_FRESH = 3, SS_OVER_F = 4,
       SS_OVER_T = 5, SS_MAX_OVER = 6, SS_MAX_F = 7, SS_FORCE = 8, SS_TRUSTED_P = 11,
       SS_TRUSTED_Q = 14, SS_WRENCH = 18, SS_HOLD = 24, SS_HOLD_T0 = 25, SS_FROM = 26,
       SS_ANCHOR = 29, SS_HOLD_Q = 32, SS_CHECKS = 36, SS_SPECIAL = 37, SS_WATCH_TREE = 38,
       SS_LAST_BEAT = 39, SS_FRESH = 40, SS_STEPPED = 41, SS_SAMPLE = 42, SS_OUT = 62,
       SS_SIZE = 82 };
enum { LIM_FORCE = 0, LIM_TORQUE = 1, LIM_SAMPLES = 2, LIM_STALE = 3, LIM_DEADLINE = 4,
       LIM_TAU = 5, LIM_TORQUE_FB = 6, LIM_SIZE = 7 };
enum { SAMPLE_SIZE = 20 };
/* signal accumulators (WrenchSignals) */
enum { SG_N = 0, SG_SX = 1, SG_SY = 2, SG_SZ = 3, SG_SN = 4, SG_HAS_LP = 5, SG_LP = 6,
       SG_ALPHA = 10, SG_SIZE = 11 };

/* One run's loop: what mt_periods reads and writes (the robot's own arrays and MuJoCo's
 * data, the packed Python state). Field for field the Structure in loop.py. */
typedef struct {
    void *mj_step1, *mj_step2, *mj_jac_site, *mj_solve_m, *mju_sub_quat, *mju_rot_vec_quat;
    void *dgemv, *dgemm, *dgesv;
    void *model, *data;
    i64 site, substeps, countdown, refresh, d0, n, arm, nv, nu;
    i64 n_rigid, n_hanging, n_ext, log_steps, log_cap;
    double time, timestep, max_contact_sq, m_sum, g, kq, dq, two_zeta;
    double *ss, *lim, *mgst, *cfg, *out, *wr, *sample, *ref, *sig;
    /* sensors: TCP frame sensors (13), F/T (6), F/T site and TCP frames, data.xipos, the
     * rigid tool bodies and masses, the hanging parts (rows of 8) */
    double *state13, *ft, *ft_xmat, *ft_xpos, *tool_xpos, *tool_xmat, *xipos;
    i64 *rigid;
    double *m_rigid, *hanging;
    /* the impedance law */
    double *k, *dvec, *twist, *err, *rotvec, *f, *kerr, *tau, *tau0, *dqv, *tau_null;
    double *qvel, *bias, *quat, *q_home, *qpos_arm, *qvel_arm, *ctrl, *lo, *hi;
    double *jac, *minv_jt, *lam, *null_t, *jmj, *lm, *nt, *work;
    i64 *ipiv, *ints;
    /* truth statistics, torque log */
    double *ext, *log, *dctrl;
} MtLoop;

/* ---- numpy's BLAS calls ------------------------------------------------------------------ */

/* np.dot(a, x, out=y), a: m x n C-contiguous */
void mt_gemv(void *fn, const double *a, i64 m, i64 n, const double *x, double *y) {
    ((gemv_fn)fn)(ROW_MAJOR, NO_TRANS, m, n, 1.0, a, n, x, 1, 0.0, y, 1);
}

/* np.dot(a.T, x, out=y), a: m x n C-contiguous (a.T is F-contiguous) */
void mt_gemv_t(void *fn, const double *a, i64 m, i64 n, const double *x, double *y) {
    ((gemv_fn)fn)(COL_MAJOR, NO_TRANS, n, m, 1.0, a, n, x, 1, 0.0, y, 1);
}

/* c = a @ b.T (a: m x k, b: n x k) */
void mt_gemm_nt(void *fn, const double *a, const double *b, i64 m, i64 n, i64 k, double *c) {
    ((gemm_fn)fn)(ROW_MAJOR, NO_TRANS, TRANS, m, n, k, 1.0, a, k, b, k, 0.0, c, n);
}

/* c = a @ b (a: m x k, b: k x n) */
void mt_gemm_nn(void *fn, const double *a, const double *b, i64 m, i64 n, i64 k, double *c) {
    ((gemm_fn)fn)(ROW_MAJOR, NO_TRANS, NO_TRANS, m, n, k, 1.0, a, k, b, n, 0.0, c, n);
}

/* c = a.T @ b (a: k x m, b: k x n) */
void mt_gemm_tn(void *fn, const double *a, const double *b, i64 m, i64 n, i64 k, double *c) {
    ((gemm_fn)fn)(ROW_MAJOR, TRANS, NO_TRANS, m, n, k, 1.0, a, m, b, n, 0.0, c, n);
}

/* out = np.linalg.inv(a), a: n x n (n <= 6); 0 where numpy raises (singular). numpy
 * solves A X = I with dgesv on a column-major copy and reads X back column-major.
 * work: 2 n^2 doubles, ipiv: n, ints: 4. */
int mt_inv(void *fn, const double *a, i64 n, double *out, double *work, i64 *ipiv, i64 *ints) {
    double *fa = work, *fb = work + n * n;
    for (i64 i = 0; i < n; i++)
        for (i64 j = 0; j < n; j++) {
            fa[i * n + j] = a[j * n + i];
            fb[i * n + j] = i == j ? 1.0 : 0.0;
        }
    ints[0] = n; ints[1] = n; ints[2] = n; ints[3] = 0;
    ((gesv_fn)fn)(&ints[0], &ints[1], fa, &ints[2], ipiv, fb, &ints[2], &ints[3]);
    if (ints[3] != 0) return 0;
    for (i64 i = 0; i < n; i++)
        for (i64 j = 0; j < n; j++) out[i * n + j] = fb[j * n + i];
    return 1;
}

/* ---- the motion generator ---------------------------------------------------------------- */

/* MotionGenerator.step's arithmetic, line for line, from state st with the sensed wrench
 * fd (finite) into out; st is not touched (mt_mg_commit makes out the state). */
void mt_mg_step(const double *cfg, const double *st, const double *fd, double *out) {
    double fdx = fd[0], fdy = fd[1], fdz = fd[2], tdx = fd[3], tdy = fd[4], tdz = fd[5];
    double t = st[MG_T], dt = st[MG_DT], n, s, lim;
    /* eq. (5): excitation on the continuous clock t, one term per sinusoid */
    double ef[3] = {cfg[CFG_CF], cfg[CFG_CF + 1], cfg[CFG_CF + 2]};
    double et[3] = {cfg[CFG_CT], cfg[CFG_CT + 1], cfg[CFG_CT + 2]};
    i64 nf = (i64)cfg[CFG_NF], ntq = (i64)cfg[CFG_NT];
    for (i64 i = 0; i < nf; i++) {
        const double *term = cfg + CFG_TERMS + 4 * i;
        ef[(int)term[0]] += term[1] * sin(term[2] * t + term[3]);
    }
    for (i64 i = 0; i < ntq; i++) {
        const double *term = cfg + CFG_TERMS + 4 * (nf + i);
        et[(int)term[0]] += term[1] * sin(term[2] * t + term[3]);
    }
    /* ---- translation: eqs. (1)-(4) */
    double px = st[MG_P], py = st[MG_P + 1], pz = st[MG_P + 2];
    double vx = st[MG_V], vy = st[MG_V + 1], vz = st[MG_V + 2];
    double k1 = cfg[CFG_K], k2 = cfg[CFG_K + 1], k3 = cfg[CFG_K + 2];
    double fx = -k1 * (px - cfg[CFG_TARGET]) + ef[0];
    double fy = -k2 * (py - cfg[CFG_TARGET + 1]) + ef[1];
    double fz = -k3 * (pz - cfg[CFG_TARGET + 2]) + ef[2];
    double f_max = cfg[CFG_FMAX];
    n = sqrt(fx * fx + fy * fy + fz * fz);
    if (n > f_max) { /* eq. (3): saturate the control force by its norm */
        s = f_max / n;
        fx = fx * s; fy = fy * s; fz = fz * s;
    }
    double b = cfg[CFG_B], inv_m = cfg[CFG_INVM];
    double ax = (fx + fdx + cfg[CFG_FW] - b * vx) * inv_m;
    double ay = (fy + fdy + cfg[CFG_FW + 1] - b * vy) * inv_m;
    double az = (fz + fdz + cfg[CFG_FW + 2] - b * vz) * inv_m;
    double a_max = cfg[CFG_AMAX];
    lim = a_max;
    n = sqrt(ax * ax + ay * ay + az * az);
    if (n > lim) {
        s = lim / n;
        ax = ax * s; ay = ay * s; az = az * s;
    }
    vx += ax * dt; vy += ay * dt; vz += az * dt;
    lim = cfg[CFG_VMAX];
    n = sqrt(vx * vx + vy * vy + vz * vz);
    if (n > lim) { /* a lowered v_max is reached braking at a_max */
        double ox = st[MG_V], oy = st[MG_V + 1], oz = st[MG_V + 2];
        double other = sqrt(ox * ox + oy * oy + oz * oz) - a_max * dt;
        if (other > lim) lim = other; /* Python's max(lim, other) */
        s = n > lim ? lim / n : 1.0;
        vx = vx * s; vy = vy * s; vz = vz * s;
    }
    out[OUT_V] = vx; out[OUT_V + 1] = vy; out[OUT_V + 2] = vz;
    out[OUT_P] = px + vx * dt; out[OUT_P + 1] = py + vy * dt; out[OUT_P + 2] = pz + vz * dt;
    /* ---- rotation: I w' + b_r w = T_c + T_d, T_c = -kappa log(q (x) q_t^-1) + T_e */
    double qw = st[MG_Q], qx = st[MG_Q + 1], qy = st[MG_Q + 2], qz = st[MG_Q + 3];
    double tw = cfg[CFG_QT], tx_ = cfg[CFG_QT + 1], ty_ = cfg[CFG_QT + 2], tz_ = cfg[CFG_QT + 3];
    double ew = qw * tw + qx * tx_ + qy * ty_ + qz * tz_;
    double ex = -qw * tx_ + qx * tw - qy * tz_ + qz * ty_;
    double ey = -qw * ty_ + qx * tz_ + qy * tw - qz * tx_;
    double ez = -qw * tz_ - qx * ty_ + qy * tx_ + qz * tw;
    if (ew < 0.0) { ew = -ew; ex = -ex; ey = -ey; ez = -ez; }
    n = sqrt(ex * ex + ey * ey + ez * ez);
    if (n > 1e-12) {
        s = 2.0 * atan2(n, ew) / n;
        ex = ex * s; ey = ey * s; ez = ez * s;
    } else {
        ex = 2.0 * ex; ey = 2.0 * ey; ez = 2.0 * ez;
    }
    double tx = -cfg[CFG_KAPPA] * ex + et[0];
    double ty = -cfg[CFG_KAPPA + 1] * ey + et[1];
    double tz = -cfg[CFG_KAPPA + 2] * ez + et[2];
    double t_max = cfg[CFG_TMAX];
    n = sqrt(tx * tx + ty * ty + tz * tz);
    if (n > t_max) {
        s = t_max / n;
        tx = tx * s; ty = ty * s; tz = tz * s;
    }
    double br = cfg[CFG_BR], inv_i = cfg[CFG_INVI];
    double wx = st[MG_W], wy = st[MG_W + 1], wz = st[MG_W + 2];
    double alx = (tx + tdx - br * wx) * inv_i;
    double aly = (ty + tdy - br * wy) * inv_i;
    double alz = (tz + tdz - br * wz) * inv_i;
    double alpha_max = cfg[CFG_ALPHAMAX];
    lim = alpha_max;
    n = sqrt(alx * alx + aly * aly + alz * alz);
    if (n > lim) {
        s = lim / n;
        alx = alx * s; aly = aly * s; alz = alz * s;
    }
    wx += alx * dt; wy += aly * dt; wz += alz * dt;
    lim = cfg[CFG_OMEGAMAX];
    n = sqrt(wx * wx + wy * wy + wz * wz);
    if (n > lim) {
        double ox = st[MG_W], oy = st[MG_W + 1], oz = st[MG_W + 2];
        double other = sqrt(ox * ox + oy * oy + oz * oz) - alpha_max * dt;
        if (other > lim) lim = other;
        s = n > lim ? lim / n : 1.0;
        wx = wx * s; wy = wy * s; wz = wz * s;
    }
    out[OUT_W] = wx; out[OUT_W + 1] = wy; out[OUT_W + 2] = wz;
    /* q <- exp(w dt) (x) q: w is in the task frame, so it multiplies from the left */
    double half = 0.5 * dt;
    double hx = wx * half, hy = wy * half, hz = wz * half;
    double hn = sqrt(hx * hx + hy * hy + hz * hz);
    if (hn > 1e-15) {
        double sh = sin(hn) / hn;
        double dw = cos(hn), dx = hx * sh, dy = hy * sh, dz = hz * sh;
        double nw = dw * qw - dx * qx - dy * qy - dz * qz;
        double nx = dw * qx + dx * qw + dy * qz - dz * qy;
        double ny = dw * qy - dx * qz + dy * qw + dz * qx;
        double nz = dw * qz + dx * qy - dy * qx + dz * qw;
        double qn = 1.0 / sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
        qw = nw * qn; qx = nx * qn; qy = ny * qn; qz = nz * qn;
    }
    out[OUT_Q] = qw; out[OUT_Q + 1] = qx; out[OUT_Q + 2] = qy; out[OUT_Q + 3] = qz;
    out[OUT_CMD] = fx; out[OUT_CMD + 1] = fy; out[OUT_CMD + 2] = fz;
    out[OUT_CMD + 3] = tx; out[OUT_CMD + 4] = ty; out[OUT_CMD + 5] = tz;
    out[OUT_T] = t;
}

/* the step in out becomes the MG's state; its clock advances one period (no drift) */
static void mg_commit(double *st, const double *out) {
    for (int i = 0; i < 13; i++) st[i] = out[i];
    double steps = st[MG_STEPS] + 1.0;
    st[MG_STEPS] = steps;
    st[MG_T] = st[MG_T0] + steps * st[MG_DT];
}

/* ---- the supervisor ---------------------------------------------------------------------- */

static double sum3(const double *a) { return 0.0 + a[0] + a[1] + a[2]; }

/* One period of Supervisor._period from sample (t, p, q, twist, wrench): the 13 reference
 * floats (as reference_floats gives them) into ref and OK, or SPECIAL with nothing changed
 * (a fault, a stale deadline, a limit, a pending e-stop, the tree's deadline, an MG that
 * would fault, a reference that would raise). out, wr: scratch. */
int mt_sup_period(double *ss, const double *lim, const double *sample, double *mgst,
                  const double *cfg, double *out, double *wr, double *ref) {
    if (ss[SS_SPECIAL] != 0.0) return SPECIAL;
    double steps = ss[SS_STEPS] + 1.0;
    double now = steps * ss[SS_DT];
    int fresh = 0;
    double over_f = ss[SS_OVER_F], over_t = ss[SS_OVER_T], f = 0.0;
    if (ss[SS_CHECKS] != 0.0) {
        if (!(sample[0] > ss[SS_LAST_T])) { /* also a NaN timestamp */
            if (now - ss[SS_LAST_FRESH] > lim[LIM_STALE]) return SPECIAL; /* stale_sensor */
        } else {
            /* sum(p + q + v) and sum(w): one isfinite on the plain left-to-right sum */
            double acc = 0.0;
            for (int i = 1; i < 14; i++) acc += sample[i];
            if (!isfinite(acc)) return SPECIAL; /* non_finite_pose */
            acc = 0.0;
            for (int i = 14; i < 20; i++) acc += sample[i];
            if (!isfinite(acc)) return SPECIAL; /* non_finite_wrench */
            const double *w = sample + 14;
            f = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            double t = sqrt(w[3] * w[3] + w[4] * w[4] + w[5] * w[5]);
            over_f = f > lim[LIM_FORCE] ? over_f + 1.0 : 0.0;
            over_t = t > lim[LIM_TORQUE] ? over_t + 1.0 : 0.0;
            if (over_f >= lim[LIM_SAMPLES] || over_t >= lim[LIM_SAMPLES]) return SPECIAL;
            fresh = 1;
        }
        if (ss[SS_WATCH_TREE] != 0.0 && now - ss[SS_LAST_BEAT] > lim[LIM_DEADLINE])
            return SPECIAL; /* tree_stall */
    }
    if (fresh) { /* the MG's wrench: this sample's, or the last good one (stale) */
        for (int i = 0; i < 6; i++) wr[i] = sample[14 + i];
        if (lim[LIM_TORQUE_FB] == 0.0) wr[3] = wr[4] = wr[5] = 0.0;
    } else {
        for (int i = 0; i < 6; i++) wr[i] = ss[SS_WRENCH + i];
    }
    int hold = ss[SS_HOLD] != 0.0;
    if (hold) { /* Supervisor._hold_floats */
        double t0 = ss[SS_HOLD_T0];
        if (t0 != t0) t0 = now;
        double x = now - t0;
        double a = exp(-(x > 0.0 ? x : 0.0) / lim[LIM_TAU]);
        for (int i = 0; i < 3; i++) {
            double ai = ss[SS_ANCHOR + i];
            ref[i] = ai + (ss[SS_FROM + i] - ai) * a;
        }
        for (int i = 0; i < 4; i++) ref[3 + i] = ss[SS_HOLD_Q + i];
        for (int i = 0; i < 6; i++) ref[7 + i] = 0.0;
    } else {
        if (!isfinite(wr[0] + wr[1] + wr[2] + wr[3] + wr[4] + wr[5])) return SPECIAL;
        mt_mg_step(cfg, mgst, wr, out);
        for (int i = 0; i < 3; i++) {
            ref[i] = out[OUT_P + i];
            ref[7 + i] = out[OUT_V + i];
            ref[10 + i] = out[OUT_W + i];
        }
        for (int i = 0; i < 4; i++) ref[3 + i] = out[OUT_Q + i];
    }
    /* reference_floats: finite (its sums, grouped as there), unit quaternion */
    double s_q = 0.0 + ref[3] + ref[4] + ref[5] + ref[6];
    if (!isfinite(sum3(ref) + s_q + sum3(ref + 7) + sum3(ref + 10))) return SPECIAL;
    double qw = ref[3], qx = ref[4], qy = ref[5], qz = ref[6];
    double norm = sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    if (norm < 1e-9) return SPECIAL;
    if (fabs(norm - 1.0) > 1e-12) {
        ref[3] = qw / norm; ref[4] = qx / norm; ref[5] = qy / norm; ref[6] = qz / norm;
    }
    /* ---- commit */
    ss[SS_STEPS] = steps;
    for (int i = 0; i < SAMPLE_SIZE; i++) ss[SS_SAMPLE + i] = sample[i];
    ss[SS_FRESH] = fresh ? 1.0 : 0.0;
    if (fresh) {
        ss[SS_LAST_T] = sample[0];
        ss[SS_LAST_FRESH] = now;
        for (int i = 0; i < 3; i++) {
            ss[SS_FORCE + i] = sample[14 + i];
            ss[SS_TRUSTED_P + i] = sample[1 + i];
        }
        for (int i = 0; i < 4; i++) ss[SS_TRUSTED_Q + i] = sample[4 + i];
        if (f > ss[SS_MAX_F]) ss[SS_MAX_F] = f;
        ss[SS_OVER_F] = over_f;
        ss[SS_OVER_T] = over_t;
        if (over_f > ss[SS_MAX_OVER]) ss[SS_MAX_OVER] = over_f;
        for (int i = 0; i < 6; i++) ss[SS_WRENCH + i] = wr[i];
    }
    if (!hold) {
        mg_commit(mgst, out);
        for (int i = 0; i < OUT_SIZE; i++) ss[SS_OUT + i] = out[i];
        ss[SS_STEPPED] = 1.0;
    }
    return OK;
}

/* ---- the robot ----------------------------------------------------------------------------- */

/* SimRobot.state_floats into L->sample: time, TCP pose and twist (w >= 0), the environment
 * wrench at the TCP with the tool's weight compensated (SimRobot._wrench_floats). */
static void read_sample(MtLoop *L) {
    double *smp = L->sample;
    const double *sd = L->state13, *r = L->ft_xmat, *ft = L->ft;
    smp[0] = L->time;
    for (int i = 0; i < 3; i++) smp[1 + i] = sd[i];
    if (sd[3] < 0.0) { /* q and -q are the same rotation; report w >= 0 */
        for (int i = 0; i < 4; i++) smp[4 + i] = -sd[3 + i];
    } else {
        for (int i = 0; i < 4; i++) smp[4 + i] = sd[3 + i];
    }
    for (int i = 0; i < 6; i++) smp[8 + i] = sd[7 + i];
    double fx = ft[0], fy = ft[1], fz = ft[2], tx = ft[3], ty = ft[4], tz = ft[5];
    double Fx = r[0] * fx + r[1] * fy + r[2] * fz;
    double Fy = r[3] * fx + r[4] * fy + r[5] * fz;
    double Fz = r[6] * fx + r[7] * fy + r[8] * fz;
    double Tx = r[0] * tx + r[1] * ty + r[2] * tz;
    double Ty = r[3] * tx + r[4] * ty + r[5] * tz;
    double Tz = r[6] * tx + r[7] * ty + r[8] * tz;
    double ptx = L->tool_xpos[0], pty = L->tool_xpos[1];
    double lx = L->ft_xpos[0] - ptx, ly = L->ft_xpos[1] - pty;
    double lz = L->ft_xpos[2] - L->tool_xpos[2];
    Tx += ly * Fz - lz * Fy; /* torque of the parent's force about the TCP */
    Ty += lz * Fx - lx * Fz;
    Tz += lx * Fy - ly * Fx;
    const double *com = L->xipos + 3 * L->rigid[0];
    double sx = com[0] * L->m_rigid[0], sy = com[1] * L->m_rigid[0];
    for (i64 j = 1; j < L->n_rigid; j++) {
        com = L->xipos + 3 * L->rigid[j];
        sx = sx + com[0] * L->m_rigid[j];
        sy = sy + com[1] * L->m_rigid[j];
    }
    double m_sum = L->m_sum;
    double cgx = sx / m_sum - ptx, cgy = sy / m_sum - pty;
    double g_rigid = m_sum * L->g;
    double wtx = cgy * g_rigid, wty = cgx * g_rigid, fz_w = -Fz + g_rigid;
    const double *tm = L->tool_xmat;
    for (i64 h = 0; h < L->n_hanging; h++) { /* rows: weight, #terms, (k, offset) x 3 */
        const double *row = L->hanging + 8 * h;
        double weight = row[0], crx = 0.0, cry = 0.0;
        for (int j = 0; j < (int)row[1]; j++) {
            int k = (int)row[2 + 2 * j];
            double o = row[3 + 2 * j];
            if (j == 0) {
                crx = tm[k] * o; cry = tm[3 + k] * o;
            } else {
                crx += tm[k] * o; cry += tm[3 + k] * o;
            }
        }
        wtx = wtx + cry * weight;
        wty = wty + crx * weight;
        fz_w = fz_w + weight;
    }
    smp[14] = -Fx; smp[15] = -Fy; smp[16] = fz_w;
    smp[17] = -Tx + wtx; smp[18] = -Ty - wty; smp[19] = -Tz;
}

/* ArmSim._refresh_dynamics: Lambda, the damping D and the null-space projector; 0 where
 * numpy's inv would raise (a singular J M^-1 J^T). */
static int refresh_dynamics(MtLoop *L) {
    i64 nv = L->nv, d0 = L->d0, n = L->n;
    ((solve_fn)L->mj_solve_m)(L->model, L->data, L->minv_jt, L->jac, 6);
    mt_gemm_nt(L->dgemm, L->jac, L->minv_jt, 6, 6, nv, L->jmj); /* J M^-1 J^T */
    if (!mt_inv(L->dgesv, L->jmj, 6, L->lam, L->work, L->ipiv, L->ints)) return 0;
    for (int i = 0; i < 6; i++) L->dvec[i] = L->two_zeta * sqrt(L->k[i] * L->lam[i * 6 + i]);
    mt_gemm_nn(L->dgemm, L->lam, L->minv_jt, 6, nv, 6, L->lm);
    mt_gemm_tn(L->dgemm, L->jac, L->lm, nv, nv, 6, L->nt);
    for (i64 i = 0; i < n; i++)
        for (i64 j = 0; j < n; j++)
            L->null_t[i * n + j] = (i == j ? 1.0 : 0.0) - L->nt[(d0 + i) * nv + d0 + j];
    return 1;
}

/* The robot's law into data.ctrl: ArmSim._apply_control (arm), or GantrySim's (the same
 * without the refresh and the null-space task); clipped as np.minimum / np.maximum clip
 * (NaN propagating). 0 where the refresh fails. */
static int impedance_law(MtLoop *L) {
    i64 nv = L->nv, d0 = L->d0, n = L->n;
    const double *ref = L->ref;
    ((jac_fn)L->mj_jac_site)(L->model, L->data, L->jac, L->jac + 3 * nv, (int)L->site);
    if (L->arm) {
        L->countdown -= 1;
        if (L->countdown <= 0) {
            if (!refresh_dynamics(L)) return 0;
            L->countdown = L->refresh;
        }
    }
    /* SimRobot._pose_error: (p_ref - p, rotation vector of q_ref q^-1 in the world) */
    for (int i = 0; i < 3; i++) L->err[i] = ref[i] - L->tool_xpos[i];
    ((quat3_fn)L->mju_sub_quat)(L->rotvec, ref + 3, L->quat);
    ((quat3_fn)L->mju_rot_vec_quat)(L->err + 3, L->rotvec, L->quat);
    mt_gemv(L->dgemv, L->jac, 6, nv, L->qvel, L->twist);
    for (int i = 0; i < 6; i++) {
        L->f[i] = ref[7 + i] - L->twist[i];
        L->f[i] *= L->dvec[i];
        L->kerr[i] = L->k[i] * L->err[i];
        L->f[i] += L->kerr[i];
    }
    mt_gemv_t(L->dgemv, L->jac, 6, nv, L->f, L->tau);
    for (i64 i = 0; i < nv; i++) L->tau[i] += L->bias[i];
    if (L->arm) { /* the null-space posture task tau0 = K_q (q_home - q) - D_q q' */
        for (i64 i = 0; i < n; i++) {
            L->tau0[i] = L->q_home[i] - L->qpos_arm[i];
            L->tau0[i] *= L->kq;
            L->dqv[i] = L->qvel_arm[i] * L->dq;
            L->tau0[i] -= L->dqv[i];
        }
        mt_gemv(L->dgemv, L->null_t, n, n, L->tau0, L->tau_null);
        for (i64 i = 0; i < n; i++) L->tau[d0 + i] += L->tau_null[i];
    }
    for (i64 i = 0; i < n; i++) {
        double a = L->tau[d0 + i], h = L->hi[i], lo = L->lo[i];
        double c = (a < h || a != a) ? a : h;
        L->ctrl[i] = (c > lo || c != c) ? c : lo;
    }
    return 1;
}

/* SimRobot.step(1) after the law: mj_step2, the physics substeps, mj_step1. The simulated
 * time advances by the timestep per mj_step2, as MuJoCo's mj_advance does (loop.py checks
 * it against MjData.time after every call). Then SimScene.record_step. */
static void physics(MtLoop *L) {
    mm_fn step1 = (mm_fn)L->mj_step1, step2 = (mm_fn)L->mj_step2;
    step2(L->model, L->data);
    L->time += L->timestep;
    for (i64 i = 0; i < L->substeps - 1; i++) {
        step1(L->model, L->data);
        step2(L->model, L->data);
        L->time += L->timestep;
    }
    step1(L->model, L->data);
    double top = L->max_contact_sq;
    for (i64 r = 0; r < L->n_ext; r++) {
        const double *row = L->ext + 6 * r;
        double f = row[3] * row[3] + row[4] * row[4] + row[5] * row[5];
        if (f > top) top = f;
    }
    L->max_contact_sq = top;
}

/* WrenchSignals.add of the supervisor's last good force, and ControlLog.log */
static void signals_and_log(MtLoop *L) {
    double *sig = L->sig;
    const double *ss = L->ss;
    double fx = ss[SS_FORCE], fy = ss[SS_FORCE + 1], fz = ss[SS_FORCE + 2];
    double n = sqrt(fx * fx + fy * fy + fz * fz);
    sig[SG_N] += 1.0;
    sig[SG_SX] += fx; sig[SG_SY] += fy; sig[SG_SZ] += fz; sig[SG_SN] += n;
    double a = sig[SG_ALPHA];
    if (a != 0.0) {
        if (sig[SG_HAS_LP] == 0.0) {
            sig[SG_HAS_LP] = 1.0;
            sig[SG_LP] = fx; sig[SG_LP + 1] = fy; sig[SG_LP + 2] = fz; sig[SG_LP + 3] = n;
        } else {
            sig[SG_LP] += a * (fx - sig[SG_LP]);
            sig[SG_LP + 1] += a * (fy - sig[SG_LP + 1]);
            sig[SG_LP + 2] += a * (fz - sig[SG_LP + 2]);
            sig[SG_LP + 3] += a * (n - sig[SG_LP + 3]);
        }
    }
    if (L->log_steps < L->log_cap) {
        double *row = L->log + L->log_steps * L->nu;
        for (i64 j = 0; j < L->nu; j++) row[j] = L->dctrl[j];
        L->log_steps += 1;
    }
}

/* Up to n control periods; *ran: the periods done; returns OK, SPECIAL (the reference must
 * run the next period, nothing of it changed) or LINALG (the arm's refresh failed after
 * the period's supervisor step, where numpy raises). given: the sample is the caller's
 * (one period), not the sensors'. */
int mt_periods(MtLoop *L, i64 n, int given, i64 *ran) {
    for (i64 i = 0; i < n; i++) {
        if (!given) read_sample(L);
        if (mt_sup_period(L->ss, L->lim, L->sample, L->mgst, L->cfg, L->out, L->wr, L->ref) != OK) {
            *ran = i;
            return SPECIAL;
        }
        if (!impedance_law(L)) {
            *ran = i;
            return LINALG;
        }
        physics(L);
        signals_and_log(L);
    }
    *ran = n;
    return OK;
}

/* The layout constants, for the Python side to check against its own. */
i64 mt_layout(i64 *out) {
    const i64 v[] = {
        MG_SIZE, OUT_SIZE, CFG_TERMS, SS_SIZE, LIM_SIZE, SAMPLE_SIZE, SG_SIZE,
        MG_T, MG_T0, MG_STEPS, MG_DT, OUT_CMD, OUT_T, CFG_NF, CFG_NT, CFG_INVM, CFG_OMEGAMAX,
        SS_WRENCH, SS_HOLD_Q, SS_LAST_BEAT, SS_SAMPLE, SS_OUT, LIM_TORQUE_FB, SG_ALPHA,
        (i64)sizeof(MtLoop), (i64)offsetof(MtLoop, time), (i64)offsetof(MtLoop, ss),
        (i64)offsetof(MtLoop, ipiv), (i64)offsetof(MtLoop, dctrl),
    };
    const i64 count = (i64)(sizeof(v) / sizeof(v[0]));
    for (i64 i = 0; i < count; i++) out[i] = v[i];
    return count;
}

/* Imported, the library is an empty module: its functions are for ctypes (native.py). */
static struct PyModuleDef kernels_module = {
    PyModuleDef_HEAD_INIT, "_kernels",
    "motiontree's compiled 1 kHz kernels: C functions loaded with ctypes "
    "(motiontree.runtime.compiled.native), no Python API.",
    -1, NULL, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__kernels(void) { return PyModule_Create(&kernels_module); }
