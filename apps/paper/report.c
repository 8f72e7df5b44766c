/* sok3 paper: REPORT.md, every figure, the tables beside the paper's numbers and where and why our
 * results differ, from the measurements in the context. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "paper_impl.h"
#include "table1.h"

#ifdef SOK3_HAVE_GSL
#define SOK3_GSL_VERSION paper_gsl_version()
#else
#define SOK3_GSL_VERSION "(none)"
#endif

static void fmt_num(FILE *f, double v, const char *fmt)
{
    if (isnan(v))
        fputs("–", f);
    else
        fprintf(f, fmt, v);
}

/* The cheapest measured run of fig_wp whose error is at most target: its method and parameter
 * into name/param, its CPU time returned (INFINITY if none reaches it). only: restrict to a method. */
static double wp_cheapest(const paper_ctx *c, double target, const char *only, const char **name, char *param, size_t np)
{
    double best = INFINITY;
    *name = NULL;
    param[0] = '\0';
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < c->f12.ndyn; ++j)
            if (c->f12.dyn[k][j].err_exact <= target && c->f12.dyn[k][j].cpu < best && (!only || !strcmp(only, paper_steppers[k]->name))) {
                best = c->f12.dyn[k][j].cpu;
                *name = paper_steppers[k]->name;
                snprintf(param, np, "dt = 2^-%d", c->f12.dyn[k][j].e);
            }
    for (int kind = 0; c->wp.have_peers && kind < NPEER; ++kind)
        for (int j = 0; j < c->wp.npeer[kind]; ++j) {
            const wp_result *r = &c->wp.peer[kind][j];
            if (r->err <= target && r->cpu < best && (!only || !strcmp(only, paper_peer_names[kind]))) {
                best = r->cpu;
                *name = paper_peer_names[kind];
                if (kind < 2)
                    snprintf(param, np, "dt = 2^-%d", r->e);
                else
                    snprintf(param, np, "tol = %.0e", r->tol);
            }
        }
    return best;
}

static const drift_result *drift_of(const paper_ctx *c, const char *name)
{
    for (int i = 0; i < c->wp.ndrift; ++i)
        if (!strcmp(c->wp.drift[i].name, name)) return &c->wp.drift[i];
    return NULL;
}

static int report_wp(const paper_ctx *c, FILE *f)
{
    fprintf(f,
            "\n## Speed against error: the kit beside GSL's odeiv2 ([fig_wp.csv](fig_wp.csv), "
            "[table_drift.csv](table_drift.csv))\n\n![Fig. WP](fig_wp.png)\n\n"
            "Error (53) against the long double elliptic solution on [0, 30] vs CPU time (median of %d repeats). "
            "Lewis–Simo and Munthe–Kaas: the runs of Figs. 1–2 (dt = 2^-3..2^-%d, error over every step). ",
            c->repeats, c->f12.dyn[0][c->f12.ndyn - 1].e);
    if (!c->wp.have_peers) {
        fputs("**GSL was not found when this sok3 was built: the peers (GSL's rk4, rk4imp and rk8pd) were not "
              "measured**, and the table below has the kit's methods only.\n\n",
              f);
    } else {
        fprintf(f,
                "GSL %s odeiv2: `gsl_odeiv2_step_rk4` and `gsl_odeiv2_step_rk4imp` (2-stage Gauss, preserves "
                "quadratic invariants; the Jacobian of rhs exact by polarisation, rhs being quadratic; Newton at "
                "epsabs = epsrel = 1e-14) called step by step at the same dts, error over every step; "
                "`gsl_odeiv2_step_rk8pd` under `gsl_odeiv2_driver` (epsabs = epsrel = tol, tol = 1e-3..%.0e), "
                "output and error at t = 1, 2, ..., 30 (an output time ends a step, so finer output would cap its "
                "step size). GSL's rk4 and rk4imp estimate their error by step doubling on every step: a step of "
                "size dt is two steps of dt/2 plus one of dt (3x the work), and the result is the two half "
                "steps'; that is what a GSL user pays, and what the figure shows.\n\n",
                SOK3_GSL_VERSION, c->wp.peer[2][c->wp.npeer[2] - 1].tol);
    }
    fputs("| method | dt or tol | steps | CPU [s] | error (53) |\n|---|---|---|---|---|\n", f);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < c->f12.ndyn; ++j)
            fprintf(f, "| %s | 2^-%d | %ld | %.3e | %.3e |\n", paper_steppers[k]->name, c->f12.dyn[k][j].e, c->f12.dyn[k][j].steps,
                    c->f12.dyn[k][j].cpu, c->f12.dyn[k][j].err_exact);
    for (int kind = 0; c->wp.have_peers && kind < NPEER; ++kind)
        for (int j = 0; j < c->wp.npeer[kind]; ++j) {
            const wp_result *r = &c->wp.peer[kind][j];
            if (kind < 2)
                fprintf(f, "| %s | 2^-%d | %lu | %.3e | %.3e |\n", paper_peer_names[kind], r->e, r->steps, r->cpu, r->err);
            else
                fprintf(f, "| %s | %.0e | %lu | %.3e | %.3e |\n", paper_peer_names[kind], r->tol, r->steps, r->cpu, r->err);
        }
    fprintf(f,
            "\n### Invariant drift over T = %.0e ([table_drift.csv](table_drift.csv))\n\n"
            "Fixed steps at dt = 1/8 (H and K after every step)%s",
            c->wp.drift_t, c->wp.have_peers ? "; rk8pd at tol = " : "");
    if (c->wp.have_peers) fprintf(f, "%.0e with output at t = 1, 2, ... (H and K there)", paper_drift_tol);
    fputs(".\n\n| method | dt | tol | steps | CPU [s] | max \\|H/H0 - 1\\| | max \\|K/K0 - 1\\| |\n"
          "|---|---|---|---|---|---|---|\n",
          f);
    for (int i = 0; i < c->wp.ndrift; ++i) {
        const drift_result *r = &c->wp.drift[i];
        fprintf(f, "| %s | ", r->name);
        fmt_num(f, r->dt, "%g");
        fputs(" | ", f);
        fmt_num(f, r->tol, "%.0e");
        fprintf(f, " | %lu | %.3f | %.3e | %.3e |\n", r->steps, r->cpu, r->dh, r->dk);
    }
    /* where each method wins, from the measured values */
    fputs("\n**Where each method wins.** Cheapest measured run reaching an error (53) of at most", f);
    static const double targets[] = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10};
    int first = 1;
    for (size_t t = 0; t < sizeof targets / sizeof targets[0]; ++t) {
        const char *name, *lsname;
        char param[64], lsparam[64];
        const double cost = wp_cheapest(c, targets[t], NULL, &name, param, sizeof param);
        const double cls = wp_cheapest(c, targets[t], "lewis_simo", &lsname, lsparam, sizeof lsparam);
        if (!name) continue;
        fprintf(f, "%s %.0e: %s (%s, %.2e s", first ? "" : ";", targets[t], name, param, cost);
        if (lsname && strcmp(name, "lewis_simo"))
            fprintf(f, "; Lewis–Simo needs %.2e s, %.1f times more, at %s", cls, cls / cost, lsparam);
        else if (!lsname)
            fputs("; no Lewis–Simo run reaches it", f);
        fputc(')', f);
        first = 0;
    }
    fputs(".", f);
    if (first) fputs(" (none of the targets is reached)", f);
    const drift_result *ls = drift_of(c, "lewis_simo"), *mk = drift_of(c, "munthe_kaas");
    fprintf(f,
            " Over T = %.0e at dt = 1/8 Lewis–Simo keeps H and K to %.1e and %.1e, Munthe–Kaas to %.1e and %.1e "
            "(its H as far as the simplified Newton iteration solves the step)",
            c->wp.drift_t, ls->dh, ls->dk, mk->dh, mk->dk);
    if (c->wp.have_peers) {
        const drift_result *rk4 = drift_of(c, "gsl_rk4"), *imp = drift_of(c, "gsl_rk4imp"), *p8 = drift_of(c, "gsl_rk8pd");
        const char *n8, *nimp;
        char q8[64], qimp[64];
        const double tight = 1e-8;
        const double c8 = wp_cheapest(c, tight, "gsl_rk8pd", &n8, q8, sizeof q8);
        const double cimp = wp_cheapest(c, tight, "gsl_rk4imp", &nimp, qimp, sizeof qimp);
        fprintf(f,
                "; GSL's rk4imp, whose Gauss scheme preserves quadratic invariants, keeps them to %.1e and %.1e "
                "(its Newton tolerance), while GSL's rk4 drifts by %.1e in H and %.1e in K (%.0e times Lewis–Simo's "
                "H drift) and rk8pd at tol = 1e-10 by %.1e and %.1e. ",
                imp->dh, imp->dk, rk4->dh, rk4->dk, rk4->dh / fmax(ls->dh, 1e-300), p8->dh, p8->dk);
        if (n8 && nimp)
            fprintf(f, "For an error of 1e-8 rk8pd costs %.2e s (%s) against rk4imp's %.2e s (%s), %.0f times less. ", c8,
                    q8, cimp, qimp, cimp / c8);
        fputs("So: ", f);
        const char *cheap_name;
        char cheap_param[64];
        wp_cheapest(c, 1e-6, NULL, &cheap_name, cheap_param, sizeof cheap_param);
        if (cheap_name) {
            const drift_result *cd = drift_of(c, cheap_name);
            fprintf(f, "for accuracy over a finite horizon %s (%s) is the cheapest at an error of 1e-6", cheap_name,
                    cheap_param);
            if (cd && (cd->dh > 100 * ls->dh || cd->dk > 100 * ls->dk))
                fprintf(f, ", but it does not keep H and K (%.1e and %.1e over T = %.0e)", cd->dh, cd->dk, c->wp.drift_t);
            fputs("; ", f);
        }
        const double ratio = imp->cpu / fmax(ls->cpu, 1e-9);
        fprintf(f,
                "for long runs where H and K must hold, Lewis–Simo (%.1e, %.1e) and rk4imp (%.1e, %.1e) keep them, "
                "and Lewis–Simo takes %.2g times the CPU time of rk4imp over the same long run (%.3f s against "
                "%.3f s, both at dt = 1/8, where rk4imp is the more accurate per step: order 4 against 2); ",
                ls->dh, ls->dk, imp->dh, imp->dk, 1 / ratio, ls->cpu, imp->cpu);
        int rk4_wins = 0;
        for (size_t t = 0; t < sizeof targets / sizeof targets[0]; ++t) {
            const char *name;
            char param[64];
            wp_cheapest(c, targets[t], NULL, &name, param, sizeof param);
            if (name && !strcmp(name, "gsl_rk4")) rk4_wins = 1;
        }
        fprintf(f, "GSL's explicit rk4 is %s, and it drifts by %.1e in H over T = %.0e (%s rk8pd's %.1e).\n",
                rk4_wins ? "the cheapest at some of these targets" : "the cheapest at none of these targets",
                rk4->dh, c->wp.drift_t, rk4->dh > p8->dh ? "more than" : "less than", p8->dh);
    } else {
        fputs(". The peers were not measured (no GSL), so there is nothing to compare against here.\n", f);
    }
    return 1;
}

int paper_report(paper_ctx *c)
{
    FILE *f = paper_open_out(c, "REPORT.md");
    if (!f) return 0;
    const dyn_result *ls = c->f12.dyn[0], *mk = c->f12.dyn[1];
    const int last = c->f12.ndyn - 1;
    fprintf(f, "# sok3 paper: reproducing the paper's sections 4 and 6\n\n"
               "Scene `paper_s4`: I = (1, 0.7, 0.4), eps = (0, 0, 5), Pi(0) = (0, 2 cos 0.3, 2 sin 0.3), T = 30.\n"
               "Command: `sok3 paper%s`. CPU times are process CPU time, median of %d repeats, on this machine\n"
               "(the paper's: MATLAB on a 450 MHz Pentium, so only ratios between methods are comparable).\n"
               "Corrected mathematics and errata: `MATH.md` (../shared/design/MATH.md). Every number below is in\n"
               "the CSV next to its figure.\n\n",
            c->quick ? " --quick" : "", c->repeats);

    /* Figs. 1-2 */
    fprintf(f, "## Fig. 1: CPU time vs step size ([fig1.csv](fig1.csv))\n\n![Fig. 1](fig1.png)\n\n"
               "## Fig. 2: error (53) vs CPU time ([fig2.csv](fig2.csv))\n\n![Fig. 2](fig2.png)\n\n"
               "| dt | LS ns/step | LS Newton it/step | MK ns/step | MK it/step | LS error (exact) | order | MK error (exact) | LS error (vs LS 2^-13, paper) | order |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int j = 0; j < c->f12.ndyn; ++j) {
        fprintf(f, "| 2^-%d | %.1f | %.2f | %.1f | %.2f | %.3e | ", ls[j].e, ls[j].ns_per_step, ls[j].iter_per_step,
                mk[j].ns_per_step, mk[j].iter_per_step, ls[j].err_exact);
        fmt_num(f, j ? paper_order(ls[j - 1].err_exact, ls[j].err_exact, 1) : NAN, "%.2f");
        fprintf(f, " | %.3e | %.3e | ", mk[j].err_exact, ls[j].err_ls13);
        fmt_num(f, j ? paper_order(ls[j - 1].err_ls13, ls[j].err_ls13, 1) : NAN, "%.2f");
        fputs(" |\n", f);
    }
    double ratio_min = INFINITY;
    for (int j = 0; j < c->f12.ndyn; ++j)
        if (mk[j].cpu / ls[j].cpu < ratio_min) ratio_min = mk[j].cpu / ls[j].cpu;
    char crossover[512];
    snprintf(crossover, sizeof crossover,
             "At small steps we do not: there simplified Newton needs about as few iterations as full Newton "
             "(%.2f against %.2f at dt = 2^-%d) and each is cheaper (no Jacobian rebuilt), so MK is the faster "
             "of the two (%.1f against %.1f ns/step). ",
             mk[last].iter_per_step, ls[last].iter_per_step, mk[last].e, mk[last].ns_per_step, ls[last].ns_per_step);
    double mk_ls_diff = 0;
    for (int j = 0; j < c->f12.ndyn; ++j) {
        const double d = fabs(mk[j].err_exact - ls[j].err_exact) / ls[j].err_exact;
        if (d > mk_ls_diff) mk_ls_diff = d;
    }
    fprintf(f,
            "\nThe paper publishes Figs. 1–2 only as plots (no numbers), so the comparison is qualitative.\n\n"
            "**Where we differ and why.** The paper finds Lewis–Simo (LS) faster than Munthe-Kaas (MK) and "
            "\"more efficient\". Here MK takes %.2f (dt = 2^-3) to %.2f (dt = 2^-%d) times the CPU time of LS. "
            "At large steps we agree: MK's simplified Newton iteration with the frozen Jacobian DF_MK(0) "
            "converges only linearly (%.1f iterations per step at dt = 2^-3 against %.1f for LS's full Newton; "
            "MATH.md 1b), and it converges at all only once the sign of the J term in (52) is corrected "
            "(MATH.md 1, row (52): with the printed sign it diverges at dt = 1/8). %s"
            "We do not find LS more *accurate*: solved to convergence, "
            "(50) is the LS equation itself (F_MK = S^-1 F_LS, MATH.md 1b), so both give the same map and the "
            "same errors (they differ by at most %.1e relative here); any accuracy gap in the paper's Fig. 2 is "
            "an artefact of its solver settings. Both are second order (observed %.2f for LS between the two "
            "finest steps, against the exact solution). Errors are measured against the Jacobi-elliptic closed "
            "form of MATH.md 2 (long double; checked against the 40-digit `sok3ref --elliptic` to ~1e-18), not "
            "against the paper's standard \"LS at dt = 2^-13\": that standard is itself %.3e from the exact "
            "solution, so errors measured against it are biased low at fine steps (at dt = 2^-%d: %.3e against "
            "it versus %.3e true; apparent order %.2f instead of %.2f) — MATH.md 2.\n\n",
            mk[0].cpu / ls[0].cpu, mk[last].cpu / ls[last].cpu, mk[last].e, mk[0].iter_per_step,
            ls[0].iter_per_step,
            ratio_min < 1 ? crossover : "",
            mk_ls_diff,
            last ? paper_order(ls[last - 1].err_exact, ls[last].err_exact, 1) : NAN, c->std13_bias, ls[last].e,
            ls[last].err_ls13, ls[last].err_exact, last ? paper_order(ls[last - 1].err_ls13, ls[last].err_ls13, 1) : NAN,
            last ? paper_order(ls[last - 1].err_exact, ls[last].err_exact, 1) : NAN);

    /* Figs. 3-4 */
    fprintf(f,
            "## Fig. 3: first integrals, Lewis–Simo, dt = 1/8 ([fig3.csv](fig3.csv))\n\n![Fig. 3](fig3.png)\n\n"
            "## Fig. 4: first integrals, Munthe-Kaas, dt = 1/8 ([fig4.csv](fig4.csv))\n\n![Fig. 4](fig4.png)\n\n"
            "| method (dt = 1/8, T = 30) | max \\|dH/H\\| | max \\|dK/K\\| |\n|---|---|---|\n"
            "| Lewis–Simo | %.2e | %.2e |\n| Munthe-Kaas | %.2e | %.2e |\n| classical RK4 (comparison) | %.2e | %.2e |\n\n"
            "**Where we differ and why.** The paper shows both methods preserving H and K \"very favorably\" and "
            "gives no numbers. We agree and can be precise: K is conserved to round-off by both for any Newton "
            "iterate (C(X) is in SO_K(3), MATH.md 1a), and H to round-off by LS and by MK solved to the Newton "
            "tolerance 1e-14 (with a fixed small number of simplified-Newton iterations the MK energy error "
            "would be ~1e-3 per step, MATH.md 1b). The paper's text says dt = 2^-3 and its captions 1/8: the "
            "same step. Note that H and K are indefinite for this scene (Kmat = diag(-4, -4, 1), "
            "S = diag(1, 0.7, -1.6); MATH.md 0), and that the dynamics is (5) corrected, "
            "Pi_dot = (Kmat Pi) x (S^-1 Pi), not the printed Pi x S^-1 Pi (MATH.md 1). The non-symplectic RK4 at "
            "the same step drifts in both integrals, by the amounts above.\n\n",
            c->f34.hk_max[0][0], c->f34.hk_max[0][1], c->f34.hk_max[1][0], c->f34.hk_max[1][1], c->f34.hk_max[2][0], c->f34.hk_max[2][1]);

    /* Table 1 + Fig. 5 */
    fprintf(f,
            "## Table 1: attitude methods ([table1.csv](table1.csv))\n\n"
            "Pi from Lewis–Simo at dt = 2^-12 sampled at each dt (as the paper); CPU time of the attitude steps only; "
            "error (69) as the attitude distance min(|q - q_s|, |q + q_s|) maximised over t = k/8. Columns: "
            "*std* against the paper's standard (RK4 on the MRP equation at 2^-12, same Pi); *exact Pi* against "
            "RK4 at 2^-12 driven by the elliptic Pi (the paper's standard is %.2e from it: the floor of that "
            "column is the error of LS at 2^-12 in Pi); *end to end* against the same, the attitude driven by "
            "LS at the step's own dt. Orders are log2 of the error ratio per dt / 8. The paper's rows: Heun = "
            "mrp_heun, AKW (61) = akw_exp (akw_cayley is (59)), Buss and Hairer = buss/buss_paper and "
            "hairer/hairer_paper.\n\n"
            "| method | dt | ns/step | CPU s | error (std) | order | error (exact Pi) | error (end to end) | order | paper | paper CPU s | paper error | paper order |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            c->t1.std_vs_exact);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        const int row = paper_row(name);
        for (int j = 0; j < c->t1.ntab; ++j) {
            const att_result *r = &c->t1.att[k][j];
            fprintf(f, "| %s | 2^-%d | %.1f | %.2e | ", j ? "" : name, paper_tab_exps[j], r->ns_per_step, r->cpu);
            if (r->err_std == 0)
                fputs("(standard) | – | ", f);
            else {
                fprintf(f, "%.3e | ", r->err_std);
                fmt_num(f, j && c->t1.att[k][j - 1].err_std > 0 ? paper_order(c->t1.att[k][j - 1].err_std, r->err_std, 3) : NAN, "%.2f");
                fputs(" | ", f);
            }
            fprintf(f, "%.3e | %.3e | ", r->err_exact, r->err_e2e);
            fmt_num(f, j ? paper_order(c->t1.att[k][j - 1].err_e2e, r->err_e2e, 3) : NAN, "%.2f");
            if (row >= 0) {
                fprintf(f, " | %s | ", j ? "" : paper_rows[row]);
                fmt_num(f, paper_cpu[row][j], "%.2f");
                fputs(" | ", f);
                fmt_num(f, paper_err[row][j], "%.5g");
                fputs(" | ", f);
                fmt_num(f, j ? paper_order(paper_err[row][j - 1], paper_err[row][j], 3) : NAN, "%.2f");
                fputs(" |\n", f);
            } else {
                fputs(" | | | | |\n", f);
            }
        }
    }
    fprintf(f, "\n## Fig. 5: attitude error vs CPU time ([fig5.csv](fig5.csv))\n\n![Fig. 5](fig5.png)\n\n");
    /* the measured orders quoted in the paragraph */
    double o_akw = NAN, o_buss = NAN, o_bussp = NAN, o_hair = NAN, o_hairp = NAN;
    double ns[3][2] = {{NAN, NAN}, {NAN, NAN}, {NAN, NAN}}; /* akw_exp, mrp_heun, hairer: coarsest, finest */
    size_t buss_k = 0, akw_k = 0;
    double speed_lo = INFINITY, speed_hi = 0;                 /* paper CPU / ours */
    double ratio[2][2] = {{INFINITY, 0}, {INFINITY, 0}};      /* ours / paper error: Heun, AKW (61) */
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        const double o = paper_order(c->t1.att[k][0].err_std, c->t1.att[k][1].err_std, 3);
        const int which = !strcmp(name, "akw_exp") ? 0 : !strcmp(name, "mrp_heun") ? 1 : !strcmp(name, "hairer") ? 2 : -1;
        if (which >= 0) ns[which][0] = c->t1.att[k][0].ns_per_step, ns[which][1] = c->t1.att[k][c->t1.ntab - 1].ns_per_step;
        if (!strcmp(name, "akw_exp")) o_akw = o;
        if (!strcmp(name, "buss")) o_buss = o, buss_k = k;
        if (!strcmp(name, "akw_exp")) akw_k = k;
        if (!strcmp(name, "buss_paper")) o_bussp = o;
        if (!strcmp(name, "hairer")) o_hair = o;
        if (!strcmp(name, "hairer_paper")) o_hairp = o;
        const int row = paper_row(name);
        for (int j = 0; j < c->t1.ntab && row >= 0; ++j) {
            const double sp = paper_cpu[row][j] / c->t1.att[k][j].cpu;
            if (sp < speed_lo) speed_lo = sp;
            if (sp > speed_hi) speed_hi = sp;
            if (which == 0 || which == 1) {
                const double r = c->t1.att[k][j].err_std / paper_err[row][j];
                if (r < ratio[which][0]) ratio[which][0] = r;
                if (r > ratio[which][1]) ratio[which][1] = r;
            }
        }
    }
    const double buss_gain[2] = {c->t1.att[akw_k][2].err_std / c->t1.att[buss_k][2].err_std,
                                 c->t1.att[buss_k][2].cpu / c->t1.att[akw_k][2].cpu};
    fprintf(f,
            "**Where we differ and why.** The paper's Buss and Hairer rows fall by only 8 per step size / 8 "
            "(order 1) although both are second-order methods; we reproduce that with the literal algorithms "
            "(buss_paper: order %.2f, line 4 of Algorithm 3 omits the torque from Omega_dot; hairer_paper: "
            "order %.2f, (67) evaluates f with Omega_n at both ends) and the corrected ones are second order "
            "(buss %.2f, hairer %.2f) — MATH.md 1c. Heun and AKW are second order as in the paper (akw_exp %.2f). "
            "Our Heun integrates the corrected MRP kinematics, the negative of (58), with shadow-set switching "
            "(MATH.md 1c; the paper's singularity 's = 0' is really at q4 = +1), and starts from q(0) = (0,0,0,1), "
            "the same attitude as the paper's (0,0,0,-1). (59) and (61) are different maps (MATH.md 1c); the "
            "paper's AKW is (61), akw_exp. Our errors against the paper's standard are %.2f–%.2f times the "
            "paper's for Heun and %.2f–%.2f times for AKW (61): the same orders and magnitudes, not the same "
            "digits (the paper's Heun step 'over 0.1035' and its unstated MRP details cannot be matched exactly). "
            "The paper's error column also carries its standard's own bias: the standard is driven by LS at "
            "2^-12, whose Pi puts it %.2e (in attitude) from the attitude of the exact Pi, so errors at or below "
            "that level (the 2^-12 rows) measure agreement with a biased standard, not accuracy; the end-to-end "
            "column shows what a user gets. CPU times: ours are %.0e–%.0e times smaller than MATLAB's on a "
            "450 MHz Pentium. AKW is the cheapest per step at every dt, as in the paper (%.0f ns/step), but it is "
            "not the most efficient here: the corrected Buss method's error is %.0f times smaller than akw_exp's "
            "at dt = 2^-9 for %.1f times its cost (Fig. 5), so the paper's conclusion holds only against its "
            "first-order Buss. Hairer is the dearest at dt = 2^-3 (%.0f ns/step against Heun's %.0f) "
            "but its Newton iteration needs fewer iterations at small steps, so at the finest dt it costs about "
            "as much as Heun (%.0f against %.0f ns/step), where the paper has it 5 times dearer.\n",
            o_bussp, o_hairp, o_buss, o_hair, o_akw, ratio[1][0], ratio[1][1], ratio[0][0], ratio[0][1],
            c->t1.std_vs_exact, speed_lo, speed_hi, ns[0][1], buss_gain[0], buss_gain[1], ns[2][0], ns[1][0], ns[2][1], ns[1][1]);
    /* Fig. 6 */
    fprintf(f,
            "\n## Fig. 6: the MRP curve over one period of Pi ([fig6.csv](fig6.csv))\n\n![Fig. 6](fig6.png)\n\n"
            "Period of Pi from the elliptic solution (MATH.md 2): T = %.10Lf. Attitude from the identity by RK4 on "
            "the corrected MRP kinematics (shadow-set switching, %lu switch(es)), driven by Lewis–Simo at dt = T/2^%d.\n\n"
            "| | s1 | s2 | s3 | phi = 4 arccot\\|s\\| |\n|---|---|---|---|---|\n"
            "| point B, ours (rk4) | %.4f | %.4f | %.4f | %.4f |\n| point B, ours (mrp_heun) | %.4f | %.4f | %.4f | %.4f |\n"
            "| point B, paper | 0 | -0.085 | -0.337 | 4.944 |\n\n"
            "**Where we differ and why.** We reproduce point B: %.1e from the paper's s and %.1e from its angle; the paper "
            "gives three decimals. This needs the corrected kinematics (the negative of (58), MATH.md 1c) and the "
            "paper's MRP s = q/(1 - q4) with the shadow set |s| <= 1: the jump of the curve is the switch A -> A'.\n\n",
            c->period, c->f6.b_switches, E6, c->f6.b_s[0][0], c->f6.b_s[0][1], c->f6.b_s[0][2], c->f6.b_phi[0], c->f6.b_s[1][0], c->f6.b_s[1][1], c->f6.b_s[1][2], c->f6.b_phi[1],
            paper_dist_d(c->f6.b_s[0], paper_b), fabs(c->f6.b_phi[0] - paper_phi));
    /* Section 7 */
    fprintf(f,
            "## Section 7: closed forms (scene `stabilized_s7`: the same body, eps = (0, 0, 5); MATH.md 1d)\n\n"
            "a = (%.10Lf, %.10Lf, %.10Lf), eb = 1 - eps = (%.0Lf, %.0Lf, %.0Lf).\n\n"
            "| quantity | closed form | numerical check |\n|---|---|---|\n"
            "| alpha_s = arctan sqrt(eb3 a3 / a2) | %.17Lf | %.17f (bisection on the side of LS orbits, dt = 0.01) |\n"
            "| separatrix planes Pi3 = ± sqrt(eb3 a3/a2) Pi2 | slope %.15Lf | LS orbit from alpha_s (dt = 2^-10, t <= 8) stays within %.2e of the plane |\n"
            "| separatrix Pi(t) = (M tanh lam t, 2 cos a_s sech lam t, 2 sin a_s sech lam t) | M = %.10f, lam = %.10f | that LS orbit is within %.2e of it |\n"
            "| L = K - eb3 I1 H = I1/2 (a2 Pi3^2 - eb3 a3 Pi2^2) conserved | – | max drift %.2e along the 40 Fig. 7 orbits (relative to I1/2 (\\|a2\\| + \\|eb3 a3\\|) \\|Pi\\|^2) |\n"
            "| ±Pi2 a centre iff eb1 eb3 < 0 | eb1 eb3 = %.0Lf: centre; lambda^2 = eb1 eb3 a1 a3 Pi2^2 = %.6Lf | lambda^2 = %.6f by differences of rhs; orbit from (0.01, 2, 0.01) stays within %.3f of the axis (free body: lambda^2 = %.6f, leaves to %.3f) |\n\n"
            "**Where we differ and why.** (78) as printed evaluates to cos(alpha_s) = %.6Lf (its radicand is cos^2 alpha_s; the arccos is missing), not the angle; "
            "arctan sqrt(eb3 a3/a2) is, and the LS orbits agree with it to %.1e. (75) are hyperbolic, not parabolic, "
            "cylinders; the text writes eps for eb3. The stabilization holds for eps3 = 5 (eb1 eb3 < 0), not for the quoted "
            "'eps1 = eps2 = 1, eps3 < -1' (which makes S singular) — MATH.md 1d.\n\n",
            c->s7.a[0], c->s7.a[1], c->s7.a[2], c->s7.eb[0], c->s7.eb[1], c->s7.eb[2], c->s7.alpha_s, c->s7.alpha_bisect, c->s7.tan_s, c->s7.sep_plane_dev, c->s7.M_sep, c->s7.lam_sep,
            c->s7.sep_dev, c->s7.l7_drift, c->s7.eb[0] * c->s7.eb[2], c->s7.eb[0] * c->s7.eb[2] * c->s7.a[0] * c->s7.a[2] * 4, c->s7.lam2[0], c->s7.stay[0], c->s7.lam2[1], c->s7.stay[1],
            1 / sqrtl(1 + c->s7.tan_s * c->s7.tan_s), fabs(c->s7.alpha_bisect - (double)c->s7.alpha_s));
    /* Fig. 7 */
    fprintf(f,
            "## Fig. 7: orbits of the stabilized body ([fig7.csv](fig7.csv))\n\n![Fig. 7](fig7.png)\n\n"
            "Lewis–Simo at dt = 0.1, t in [0, 50], Pi(0) by (72) on beta = 0, pi/20, arccos sqrt(a1/(a1+a3)) = %.6f, pi/2. "
            "Max relative drift along the 40 orbits: L %.2e, H %.2e, K %.2e.\n\n"
            "**Where we differ and why.** (72) as printed, alpha = arcsin(2n/10) for n = 1..10, is undefined for n >= 6 "
            "(2n/10 > 1); we use sin alpha = n/10, n = 1..10, which contains the printed points (even n) and covers the "
            "meridian up to the pole alpha = pi/2. The dashed separatrix is the closed form of MATH.md 1d through "
            "alpha_s on beta = pi/2 (it joins the saddles (±M, 0, 0), M = %.4f); |Pi| is not conserved by the forced "
            "motion, so the orbits leave the sphere |Pi| = 2 (only K and H are conserved).\n\n",
            c->s7.beta7[2], c->s7.l7_drift, c->s7.h7_drift, c->s7.k7_drift, c->s7.M_sep);
    /* Figs. 8-9 */
    fprintf(f,
            "## Figs. 8–9: near the separatrix ([fig8.csv](fig8.csv), [fig9.csv](fig9.csv), [table89.csv](table89.csv))\n\n"
            "![Fig. 8](fig8.png)\n\n![Fig. 9](fig9.png)\n\n"
            "alpha = alpha_s + delta, beta = pi/2, Lewis–Simo at dt = 0.1 on [0, %g]. Double: alpha and Pi(0) in double "
            "(as MATLAB); long double: atanl, sqrtl, cosl, sinl, Newton tolerance 1e-18; binary128: sin and cos of alpha_s "
            "are algebraic (t/sqrt(1+t^2), 1/sqrt(1+t^2), t^2 = eb3 a3/a2) and computed in binary128 (square roots by "
            "Newton from long double), delta added by the addition theorem, Newton tolerance 1e-30. Pi1(0) = 0 exactly "
            "(not 2 sin alpha cos(pi/2) rounded). L is evaluated in long double (double runs) or the run's precision.\n\n"
            "| precision | delta | L(0) | min L | max L | sign changes of L | of Pi3 | of Pi2 |\n|---|---|---|---|---|---|---|---|\n",
            c->f89.n * 0.1);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d) {
            const run89 *r = &c->f89.r[p][d];
            fprintf(f, "| %s | %d eps | %+.3e | %+.3e | %+.3e | %ld | %ld | %ld |\n", paper_prec_names[p], paper_delta_eps[d], r->l0,
                    r->lmin, r->lmax, r->l_changes, r->pi3_changes, r->pi2_changes);
        }
    const run89 *d10 = &c->f89.r[0][1], *l10 = &c->f89.r[1][1];
    fprintf(f,
            "\n**Where we differ and why.** L > 0 means an orbit about ±Pi2 (Pi3 changes sign), L < 0 about ±Pi3. "
            "For delta = -10 eps the exact L(0) is %+.3e; in double the rounding of Pi(0) and the round-off of %ld steps "
            "move L over [%+.3e, %+.3e] (a spread of %.1e, %.0f%% of L(0))%s, while in long double it stays in "
            "[%+.3e, %+.3e] and%s keeps its sign. LS conserves L exactly up to round-off (MATH.md 1d), so the step size "
            "plays no part: the paper's 'qualitatively wrong' delta = -10 eps run is a round-off effect of double "
            "precision at the separatrix, where L is a few hundred ulps of its terms. delta = 0 is the separatrix itself: "
            "its L is round-off in every precision and its sign is meaningless.\n",
            l10->l0, c->f89.n, d10->lmin, d10->lmax, d10->lmax - d10->lmin, 100 * (d10->lmax - d10->lmin) / fabs(l10->l0),
            d10->l_changes ? "; it changes sign" : "; in this run it does not change sign, but the margin is small",
            l10->lmin, l10->lmax, l10->l_changes ? " does not" : "");
    if (!report_wp(c, f)) {
        fclose(f);
        return 0;
    }
    return paper_close_out(c, f, "REPORT.md");
}
