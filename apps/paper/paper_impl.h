/* sok3 paper: what the experiments share, private to apps/paper.
 *
 * One run is one `paper_ctx`: the options, the output transaction (main.c), the section 4
 * references computed once by setup (main.c), and one block of results per experiment, filled by
 * its file and read by plots.c and report.c:
 *   fig12.c   Figs. 1-2      CPU time and error (53) of Lewis-Simo and Munthe-Kaas
 *   fig34.c   Figs. 3-4      H and K along the trajectory at dt = 1/8
 *   wp.c      Fig. WP        speed against error of Pi beside the exact flow, GSL's odeiv2 (gsl_peers.c)
 *                            and CVODE (cvode_peers.c); the drift table
 *   wp_att.c  Fig. WP att    the same for (Pi, q); its reference attitude is attref.c's
 *   table1.c  Table 1, Fig. 5 the attitude methods
 *   sec7.c    Fig. 6, section 7's closed forms, Fig. 7
 *   fig89.c   Figs. 8-9      near the separatrix in double, long double and binary128
 *   plots.c   the gnuplot script and its run;  report.c  REPORT.md from report.md.in
 * Every step returns 1 on success and 0 after a message on stderr. */
#ifndef SOK3_PAPER_IMPL_H
#define SOK3_PAPER_IMPL_H

#include <math.h>
#include <stdio.h>

#include "elliptic.h"
#include "sok3/attitude.h"
#include "sok3/sok3.h"
#include "sok3/stepper.h"

enum {
    EFINE = 12,             /* the references live on t = k 2^-12 */
    NFINE = 30 << EFINE,    /* ... k = 0..NFINE, on [0, 30] */
    PATHMAX = 4096,
    NDYN = 16,              /* step sizes of Figs. 1-2 */
    N34 = 240,              /* steps of Figs. 3-4 */
    WPMAX = 16, NPEER = 3, NCVODE = 2, NDRIFT = 10,
    NOUT = 240,             /* Fig. WP's output grid: t = k/8, k = 1..NOUT */
    NOUT7 = 242,            /* Fig. WP att's: t = k h_out, h_out = T/20 (T the period of Pi), k = 1..NOUT7 */
    NPER7 = 20,             /* ... points per period */
    NWPA = 16,              /* series of the (Pi, q) figure */
    NREF = 241, NTAB = 4, NATT = 16, /* Table 1: t = k/8; step sizes; attitude methods */
    E6 = 16, N6 = 1 << E6, EVERY6 = 1 << 6,
    N7 = 500,
    MAXOUT = 32             /* files written */
};
#ifdef SOK3_HAVE_FLOAT128
enum { NPREC = 3 };
#else
enum { NPREC = 2 };
#endif
#define PI_D 3.14159265358979323846

/* the shared constants (defined beside their experiment) */
extern const sok3_stepper *const paper_steppers[2]; /* Lewis-Simo, Munthe-Kaas (fig12.c) */
extern const char *const paper_peer_names[NPEER];   /* gsl_rk4, gsl_rk4imp, gsl_rk8pd (wp.c) */
extern const char *const paper_cvode_names[NCVODE]; /* cvode_adams, cvode_bdf (wp.c) */
extern const double paper_drift_tol;                /* rk8pd's and CVODE's tolerance in the drift table (wp.c) */
extern const int paper_tab_exps[NTAB];              /* Table 1: dt = 2^-3, 2^-6, 2^-9, 2^-12 (table1.c) */
extern const double paper_b[3], paper_phi;          /* Fig. 6: the paper's point B (sec7.c) */
extern const long double paper_I7[3], paper_G7[3];  /* section 7's body (sec7.c) */
extern const char *const paper_prec_names[3];       /* Figs. 8-9 (fig89.c) */
extern const int paper_delta_eps[3];

typedef struct dyn_result {
    int e;
    long steps;
    double cpu, ns_per_step, iter_per_step, err_exact, err_ls13;
} dyn_result;

typedef struct wp_result {
    int e;           /* fixed steps: dt = 2^-e (0 for the adaptive ones); Fig. WP att: the steps per
                        output, dt = h_out / e */
    double tol;      /* rk8pd, CVODE: abstol = reltol = tol (NAN for fixed steps) */
    unsigned long steps, nrhs; /* nrhs: right-hand side evaluations (0: not counted) */
    double cpu, err; /* median CPU time [s], error (53) against the elliptic solution */
    double err_pi, err_q; /* (Pi, q): the two parts of err = max(err_pi, err_q) */
} wp_result;

/* The series of the (Pi, q) figure, one kind per way of computing it (wp_att.c). */
enum wpa_kind {
    WPA_EXACT,  /* the exact flow and a beyond-the-paper attitude method (am), dt = h_out / e */
    WPA_KIT,    /* Lewis-Simo and the paper's kit method (am), dt = h_out / e */
    WPA_GSL,    /* GSL rk8pd on the 7-dimensional system, tol */
    WPA_CVODE,  /* CVODE (peer: 0 Adams, 1 BDF) on the 7-dimensional system, tol */
    WPA_PERIODIC, /* the exact flow and am over one period at dt = h_out / e, then the monodromy
                     (sok3_trajectory_periodic) */
    WPA_NKINDS
};

typedef struct wpa_series {
    int kind, peer;
    const sok3_attitude_method *am;
    char name[48];
    int n;
    wp_result r[WPMAX];
} wpa_series;

typedef struct drift_result {
    const char *name;
    double dt, tol; /* NAN where it does not apply */
    unsigned long steps;
    double cpu, dh, dk; /* max |H/H0 - 1|, max |K/K0 - 1| on t = k/8 */
    double err_t;       /* |Pi(T) - Pi_exact(T)| */
} drift_result;

typedef struct att_result {
    int ok;
    double cpu, ns_per_step, iter_per_step, err_std, err_exact, err_e2e;
} att_result;

typedef struct run89 {
    double l0, lmin, lmax, lend;
    long l_changes, pi3_changes, pi2_changes;
} run89;

typedef struct paper_ctx {
    int quick, repeats;
    /* the output transaction (main.c): files go into tmpdir, then are renamed into outdir */
    char tmpdir[PATHMAX], outdir[PATHMAX];
    char written[MAXOUT][64];
    int nwritten;
    int commit; /* PAPER_COMMIT_* of the last commit */
    /* section 4's references (main.c) */
    const sok3_scene *scene;  /* paper_s4 */
    long double (*exact)[3];  /* the elliptic solution at t = k 2^-12 */
    double (*ls13)[3];        /* Lewis-Simo at 2^-13, at t = k 2^-12 (the paper's standard) */
    double (*pi_fine)[3];     /* Lewis-Simo at 2^-12 (the paper's Pi for section 6) */
    double (*pi_exact)[3];    /* the elliptic solution at t = k 2^-12, rounded to double */
    double std13_bias;        /* max |ls13 - exact| */
    long double period;       /* the period of Pi (elliptic solution) */
    sok3_elliptic_orbit orbit; /* that solution */
    struct {                  /* Figs. 1-2 */
        dyn_result dyn[2][NDYN];
        int ndyn;
    } f12;
    struct {                  /* Figs. 3-4: LS, MK, RK4: relative errors of H, K */
        double hk[3][N34 + 1][2];
        double hk_max[3][2];
    } f34;
    struct {                  /* Fig. WP and the drift table */
        wp_result peer[NPEER][WPMAX];
        int npeer[NPEER];
        int have_peers;
        wp_result cvode[NCVODE][WPMAX];
        int ncvode[NCVODE];
        int have_cvode;
        wp_result exact;      /* the exact flow, dt = 1/8 */
        drift_result drift[NDRIFT];
        int ndrift;
        double drift_t;
    } wp;
    struct {                  /* Fig. WP att: (Pi, q) */
        double h_out;                     /* T / NPER7 (T: the period of the exact orbit, double) */
        long double pi_ref[NOUT7 + 1][3]; /* the exact Pi at t = k h_out (long double) */
        long double q_ref[NOUT7 + 1][4];  /* attref.c at t = k h_out */
        wpa_series s[NWPA];
        int ns;
    } wpa;
    struct {                  /* Table 1, Fig. 5 */
        int ntab;
        double std_q[NREF][4], ex_q[NREF][4]; /* the paper's standard; RK4 at 2^-12 on the exact Pi */
        double std_vs_exact;
        att_result att[NATT][NTAB];
    } t1;
    struct {                  /* Fig. 6: point B by the standard, the kit's Heun (sec7.c) */
        double b_s[2][3], b_phi[2];
        unsigned long b_switches;
    } f6;
    struct {                  /* section 7 and Fig. 7 */
        const sok3_scene *scene7, *free_body; /* stabilized_s7, free_body */
        long double a[3], eb[3], alpha_s, tan_s;
        double alpha_bisect, sep_dev, sep_plane_dev, lam2[2], stay[2];
        double M_sep, lam_sep;
        double l7_drift, h7_drift, k7_drift, norm7_dev; /* norm7_dev: max ||Pi| - 2| along Fig. 7 */
        double beta7[4];
    } s7;
    struct {                  /* Figs. 8-9 */
        run89 r[3][3];
        long n;
        double (*traj)[3][3][3]; /* [step][prec][delta][component] */
    } f89;
} paper_ctx;

/* main.c: progress lines on stderr; the files of the transaction */
void paper_progress(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void paper_join(char *dst, size_t n, const char *a, const char *b);
FILE *paper_open_out(paper_ctx *c, const char *name);
int paper_close_out(const paper_ctx *c, FILE *f, const char *name);
int paper_run_program(const char *dir, char *const argv[], int quiet);
/* mkdir -p dir (`sok3 paper`'s DIR, `sok3 ensemble`'s): made[0..*nmade-1] the lengths of the
 * prefixes of dir it created, outermost first (at most PAPER_MAXDEPTH, one per "x/"); 0 with errno
 * set when a directory could not be created. paper_remove_made_dirs removes those (if empty),
 * innermost first: a failed run leaves no folder it made. */
enum { PAPER_MAXDEPTH = PATHMAX / 2 };
int paper_make_dirs(const char *dir, size_t made[], int *nmade);
void paper_remove_made_dirs(const char *dir, const size_t made[], int nmade);
/* The commit of a transaction (`sok3 paper`'s, `sok3 ensemble`'s): names[0..n-1] (n <= 2 MAXOUT + 1)
 * moved from tmpdir into outdir by ren (rename; a test passes one that fails), all or none; lnk is
 * link (a test passes one that fails as on a file system without hard links). Every destination is checked first
 * (absent, or a regular file, which is kept as a hard link in tmpdir for the undo, or moved there
 * where the file system has no hard links); a rename that
 * still fails puts back every file replaced so far. Returns PAPER_COMMIT_OK, PAPER_COMMIT_UNDONE
 * (failed, outdir as it was) or PAPER_COMMIT_BROKEN (failed, and the undo failed too: the files
 * not put back stay in tmpdir as .old-NAME), with one line on stderr for each failure, which begins
 * with program. */
enum { PAPER_COMMIT_OK, PAPER_COMMIT_UNDONE, PAPER_COMMIT_BROKEN };
/* tmpdir/.old-NAME, where paper_commit keeps the file a rename of NAME replaces (the new files'
 * names do not start with a dot): sok3 ensemble puts back what a killed commit left there. */
void paper_old_path(char *dst, size_t len, const char *tmpdir, const char *name);
int paper_commit(const char *program, const char *tmpdir, const char *outdir, const char (*names)[64], int n,
                 int (*ren)(const char *from, const char *to), int (*lnk)(const char *from, const char *to));

/* the steps, in the order main.c runs them */
/* Timings (bench/harness.h): repeats batches, each of as many runs as last 2 ms, the median. */
int paper_fig12(paper_ctx *c, int emax);
int paper_fig34(paper_ctx *c);
int paper_figwp(paper_ctx *c, int emax);
int paper_figwp_att(paper_ctx *c);
/* wp_att.c: the cheapest point of the (Pi, q) series of that kind (and peer, -1: any) whose error is at
 * most level, its series and point into *which, *at (unless NULL); INFINITY if none. */
double paper_wpa_cheapest(const paper_ctx *c, int kind, int peer, double level, const wpa_series **which,
                          const wp_result **at);
int paper_table1(paper_ctx *c);
int paper_fig6(paper_ctx *c);
int paper_sec7(paper_ctx *c);
int paper_fig7(paper_ctx *c);
int paper_fig89(paper_ctx *c);
int paper_plots(paper_ctx *c);
int paper_report(paper_ctx *c);

/* gsl_peers.c (built with SOK3_HAVE_GSL only): a GSL odeiv2 run on [0, t_end] from pi0, Pi at
 * t_end into y_end (may be NULL); the 7-dimensional (Pi, q) run of rk8pd; see there */
const char *paper_gsl_version(void);
void paper_gsl_errors_off(void); /* failures are return values, not aborts */
int paper_peer_run(const paper_ctx *c, int kind, int e, double tol, double t_end, int mode, double *err, double *dh,
                   double *dk, double y_end[3], unsigned long *steps);
int paper_gsl_att_run(const paper_ctx *c, double tol, int mode, wp_result *r);

/* cvode_peers.c (built with SOK3_HAVE_SUNDIALS only): CVODE kind 0 Adams, 1 BDF on Pi (dim 3) or
 * (Pi, q) (dim 7); see there */
const char *paper_sundials_version(void);
int paper_cvode_run(const paper_ctx *c, int kind, int dim, double tol, double t_end, int mode, wp_result *r,
                    double *dh, double *dk, double y_end[3]);

/* attref.c: the reference attitude on t = k/8 (see there) */
int paper_attitude_reference(long double (*q)[4], long double (*pi)[3], int n, double h);

/* sec7.c: L = K - eb3 I1 H of section 7 */
long double paper_l_of(const paper_ctx *c, const long double p[3]);

static inline double paper_dist_l(const double p[3], const long double q[3])
{
    long double s = 0;
    for (int i = 0; i < 3; ++i) {
        const long double d = (long double)p[i] - q[i];
        s += d * d;
    }
    return (double)sqrtl(s);
}

static inline double paper_dist_d(const double p[3], const double q[3])
{
    double s = 0;
    for (int i = 0; i < 3; ++i) s += (p[i] - q[i]) * (p[i] - q[i]);
    return sqrt(s);
}

/* The observed order between two errors whose step sizes differ by 2^ratio_log2. */
static inline double paper_order(double coarse, double fine, double ratio_log2)
{
    if (!(coarse > 0) || !(fine > 0)) return NAN;
    return log2(coarse / fine) / ratio_log2;
}

/* |H/H0 - 1| and |K/K0 - 1| into their maxima (a NaN sticks). */
static inline void paper_hk_track(const sok3_system *sys, const double pi[3], double h0, double c0, double *dh,
                                  double *dk)
{
    const double a = fabs(sys->model->energy(sys->par, pi) / h0 - 1), b = fabs(sys->model->casimir(sys->par, pi) / c0 - 1);
    if (!(a <= *dh)) *dh = a;
    if (!(b <= *dk)) *dk = b;
}

/* The tolerances of the adaptive peers in both work-precision figures: 1e-3.. a decade apart (11),
 * --quick two decades apart (5). */
static inline int paper_ntols(const paper_ctx *c) { return c->quick ? 5 : 11; }
static inline double paper_tol(const paper_ctx *c, int j) { return pow(10.0, -(3 + (c->quick ? 2 : 1) * j)); }

/* The (Pi, q) system, 7-dimensional: Pi' = rhs(Pi), q' = 1/2 q (x) (Omega, 0), Omega = I^-1 Pi
 * (sok3/attitude.h). A quadratic form in y, as rhs: the peers' Jacobians are exact by polarisation. */
static inline void paper_rhs7(const sok3_system *sys, const double y[7], double dy[7])
{
    double om[4] = {0, 0, 0, 0};
    sys->model->rhs(sys->par, y, dy);
    sys->model->omega(sys->par, y, om);
    sok3_quat_mul(y + 3, om, dy + 3);
    for (int i = 3; i < 7; ++i) dy[i] /= 2;
}

/* The error of (Pi, q) at t = k h_out (k <= NOUT7): |Pi - Pi_exact| and d(q, q_ref) into *ep, *eq
 * (maxima). */
static inline void paper_err7(const paper_ctx *c, long k, const double pi[3], const double q[4], double *ep, double *eq)
{
    const double a = paper_dist_l(pi, c->wpa.pi_ref[k]);
    long double dm = 0, dp = 0;
    for (int i = 0; i < 4; ++i) {
        dm += ((long double)q[i] - c->wpa.q_ref[k][i]) * ((long double)q[i] - c->wpa.q_ref[k][i]);
        dp += ((long double)q[i] + c->wpa.q_ref[k][i]) * ((long double)q[i] + c->wpa.q_ref[k][i]);
    }
    const double b = (double)sqrtl(dm < dp ? dm : dp);
    if (!(a <= *ep)) *ep = a;
    if (!(b <= *eq)) *eq = b;
}

#endif /* SOK3_PAPER_IMPL_H */
