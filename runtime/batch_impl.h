/* The batched Lewis-Simo step for one real type (sok3/batch.h); included by steppers.c once per
 * type right after steppers_impl.h, whose static rules it calls (check_setup_, check_numbers_,
 * checks_, continues_, predict_, uses_history_, system_scales_of_, step_scales_lane_,
 * ls_fused_outcome_, next_ok_, commit_state_ and newton_step_ itself), so that
 * every lane runs the single step's own code and expressions: the same bits by construction,
 * checked by tests/test_batch.c. What differs is only the order of work: the lanes' Newton
 * iterations run together on the batched ls_newton kernel, a lane that has converged or failed
 * frozen by its mask while the others iterate. */

#define LANES SOK3_BATCH_LANES
#define BFINITE_(x) ((x) - (x) == 0) /* FINITE of steppers_impl.h */

/* c ? a : b for c 0 or 1, as a select GCC cannot turn into conditional stores or loads (it does
 * so with ?: in the lane loops, and the next loads of the stored arrays then wait until the masked
 * stores retire): for double by the bits (exact), else ?: (no vectors there). */
SOK3_LANE_INLINE SOK3_R SOK3_F(pick_)(int c, SOK3_R a, SOK3_R b)
{
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
    uint64_t ia, ib;
    memcpy(&ia, &a, sizeof ia);
    memcpy(&ib, &b, sizeof ib);
    const uint64_t m = (uint64_t)0 - (uint64_t)c, r = (ia & m) | (ib & ~m);
    SOK3_R y;
    memcpy(&y, &r, sizeof y);
    return y;
#else
    return c ? a : b;
#endif
}

int SOK3_F(sok3_batch_par_set)(const SOK3_MODEL *model, SOK3_R *par, int lane, const SOK3_R *lane_par)
{
    if (!model || !par || !lane_par || lane < 0 || lane >= LANES) return SOK3_EINVAL;
    for (size_t p = 0; p < model->npar; ++p) par[p * LANES + (size_t)lane] = lane_par[p];
    return SOK3_OK;
}

int SOK3_F(sok3_lewis_simo_batch_init)(SOK3_F(sok3_lewis_simo_batch) * b, const SOK3_SYSTEM *const sys[], int lanes)
{
    if (!b || !sys || lanes < 1 || lanes > LANES) return SOK3_EINVAL;
    memset(b, 0, sizeof *b);
    int first = -1;
    for (int l = 0; l < LANES; ++l) {
        const SOK3_SYSTEM *s = l < lanes ? sys[l] : NULL;
        SOK3_F(sok3_workspace_init)(&b->w[l]);
        b->sys[l] = s;
        b->status[l] = s ? SOK3_OK : SOK3_EINVAL;
        if (!s) continue;
        const SOK3_MODEL *m = s->model;
        if (!m || !s->par || !m->ls_newton || !m->ls_newton_batch || m->npar > SOK3_BATCH_NPAR || (b->model && m != b->model))
            return SOK3_EINVAL;
        b->model = m;
        if (first < 0) first = l;
        SOK3_F(sok3_batch_par_set)(m, &b->par[0][0], l, s->par);
        /* the system's part of step_scales_of_, once */
        const SOK3_F(system_scales_) sc = SOK3_F(system_scales_of_)(s);
        for (int i = 0; i < 3; ++i) b->sinv[i][l] = sc.si[i];
        b->sigma[l] = sc.sigma;
        b->k[l] = sc.k;
        b->gamma[l] = sc.gamma;
    }
    if (first < 0) return SOK3_EINVAL;
    /* an inactive lane computes with the first lane's numbers (ordinary arithmetic), unused */
    for (int l = 0; l < LANES; ++l)
        if (!b->sys[l]) {
            for (size_t p = 0; p < b->model->npar; ++p) b->par[p][l] = b->par[p][first];
            for (int i = 0; i < 3; ++i) b->sinv[i][l] = b->sinv[i][first];
            b->sigma[l] = b->sigma[first];
            b->k[l] = b->k[first];
            b->gamma[l] = b->gamma[first];
        }
    return SOK3_OK;
}

/* The lanes of one step: x the iterate, p = pi_n, y, nx and det the kernel's outputs, the
 * stopping rules' scales, the lane's state (run: stepped; live: still iterating; rc: its outcome
 * so far; iters: its iterations), the accepted next (written when the lane converges, read only
 * then). */
typedef struct {
    SOK3_R x[3][LANES], p[3][LANES], y[4][LANES], nx[4][LANES], det[LANES], next[4][LANES];
    SOK3_R xb[3][LANES], xacc[3][LANES]; /* batch_newton_'s next input and accepted x */
    SOK3_R tol[LANES], xtol[LANES], target[LANES], k1[LANES], k2[LANES];
    int run[LANES], live[LANES], rc[LANES], iters[LANES], maxit[LANES];
    int next_rc[LANES]; /* commit_'s test of the accepted next (next_ok_) */
    int finite[LANES];  /* check_numbers_ */
} SOK3_F(batch_lanes_);

/* check_args_'s finiteness test (check_numbers_) of every lane at once, and the kernels' pi_n (a
 * lane whose Pi is not finite is not stepped, and computes at 0 there, unused) */
SOK3_BATCH_CLONES
static void SOK3_F(batch_numbers_)(SOK3_R dt, const SOK3_R (*restrict pi)[LANES], SOK3_F(batch_lanes_) * restrict s)
{
    for (int l = 0; l < LANES; ++l) {
        const SOK3_R pl[3] = {pi[0][l], pi[1][l], pi[2][l]};
        s->finite[l] = SOK3_F(check_numbers_)(dt, pl, NULL);
        for (int i = 0; i < 3; ++i) s->p[i][l] = BFINITE_(pl[i]) ? pl[i] : 0;
    }
}

/* The Newton iteration of every running lane, up to kmax iterations (newton_step_'s loop for
 * NEWTON_LS with the fused kernel, lane by lane: step_scales_lane_ and ls_fused_outcome_), the
 * lanes as vectors. */
SOK3_BATCH_CLONES
static void SOK3_F(batch_newton_)(const SOK3_F(sok3_lewis_simo_batch) * restrict b, SOK3_R dt, int kmax, SOK3_F(batch_lanes_) * restrict s)
{
    for (int l = 0; l < LANES; ++l) {
        const SOK3_F(system_scales_) sc = {{b->sinv[0][l], b->sinv[1][l], b->sinv[2][l]}, b->sigma[l], b->k[l], b->gamma[l]};
        const SOK3_R pl[3] = {s->p[0][l], s->p[1][l], s->p[2][l]};
        const SOK3_F(step_scales_) c = SOK3_F(step_scales_lane_)(&sc, s->tol[l], dt, pl);
        s->xtol[l] = c.xtol;
        s->target[l] = c.target;
        s->k1[l] = c.k1;
        s->k2[l] = c.k2;
        s->live[l] = s->run[l];
        s->rc[l] = SOK3_ENOCONV;
        s->iters[l] = 0;
    }
    /* The selects are pick_'s, and none reads the array it writes. So a lane that has
     * converged keeps its last iterate x_k as the kernel's input: every later iteration computes
     * its y, next and accepted x again from the same numbers, with the same bits, and after the
     * last iteration next is the kernel's output of every lane and the accepted x the outcome's
     * (xacc). The integers are selected by bit masks. */
    for (int k = 1; k <= kmax; ++k) {
        b->model->ls_newton_batch(&b->par[0][0], &s->x[0][0], &s->p[0][0], dt, &s->y[0][0], &s->nx[0][0], s->det);
        int any = 0;
        for (int l = 0; l < LANES; ++l) {
            const SOK3_F(step_scales_) c = {0, s->xtol[l], s->target[l], b->k[l], b->gamma[l], s->k1[l], s->k2[l]};
            const SOK3_R xl[3] = {s->x[0][l], s->x[1][l], s->x[2][l]};
            const SOK3_R yl[4] = {s->y[0][l], s->y[1][l], s->y[2][l], s->y[3][l]};
            SOK3_R xnew[3];
            const int r = SOK3_F(ls_fused_outcome_)(&c, s->det[l], yl, xl, xnew);
            const int on = s->live[l], iterate = on & (r == SOK3_LS_ITERATE), stop = -(on & !iterate);
            for (int i = 0; i < 3; ++i) {
                s->xb[i][l] = SOK3_F(pick_)(iterate, xnew[i], xl[i]);
                s->xacc[i][l] = SOK3_F(pick_)(r == SOK3_OK, xnew[i], xl[i]);
            }
            s->rc[l] = (r & stop) | (s->rc[l] & ~stop);
            s->iters[l] += on; /* on from iteration 1 up to the lane's last: that one's k */
            s->live[l] = iterate & (k < s->maxit[l]);
            any |= s->live[l];
        }
        memcpy(s->x, s->xb, sizeof s->x);
        if (!any) break;
    }
    /* the accepted x, next and its test (used where rc is SOK3_OK) */
    memcpy(s->x, s->xacc, sizeof s->x);
    memcpy(s->next, s->nx, sizeof s->next);
    for (int l = 0; l < LANES; ++l) {
        const SOK3_R nl[4] = {s->next[0][l], s->next[1][l], s->next[2][l], s->next[3][l]};
        s->next_rc[l] = SOK3_F(next_ok_)(nl);
    }
}

int SOK3_F(sok3_lewis_simo_batch_step)(SOK3_F(sok3_lewis_simo_batch) * b, SOK3_R dt, SOK3_R (*pi)[LANES])
{
    if (!b || !pi || !b->model) return SOK3_EINVAL;
    SOK3_F(batch_lanes_) s;
    int cont[LANES], kmax = 0;
    SOK3_F(batch_numbers_)(dt, (const SOK3_R(*)[LANES])pi, &s);
    /* each lane's checks and start, as newton_step_'s */
    for (int l = 0; l < LANES; ++l) {
        const SOK3_SYSTEM *sys = b->sys[l];
        SOK3_WS *w = &b->w[l];
        SOK3_R pl[3] = {pi[0][l], pi[1][l], pi[2][l]}, xl[3] = {0, 0, 0};
        s.run[l] = 0;
        s.maxit[l] = 0;
        s.tol[l] = 1;
        cont[l] = 0;
        if (sys && b->status[l] == SOK3_OK) {
            const int rc = SOK3_F(checks_)(SOK3_F(check_setup_)(sys, w, pl, NULL), s.finite[l]);
            if (rc) {
                w->failures += 1;
                b->status[l] = rc;
            } else {
                cont[l] = SOK3_F(continues_)(sys, w, dt, pl);
                SOK3_F(predict_)(sys, w, dt, pl, cont[l], xl);
                s.run[l] = 1;
                s.maxit[l] = w->max_iter;
                s.tol[l] = w->tol;
                kmax = w->max_iter > kmax ? w->max_iter : kmax;
            }
        }
        /* a lane not stepped computes from x = 0 (unused) */
        for (int i = 0; i < 3; ++i) s.x[i][l] = xl[i];
    }
    if (!kmax) return SOK3_OK;
    SOK3_F(batch_newton_)(b, dt, kmax, &s);
    /* each lane's outcome and commit, as newton_step_'s */
    for (int l = 0; l < LANES; ++l) {
        if (!s.run[l]) continue;
        const SOK3_SYSTEM *sys = b->sys[l];
        SOK3_WS *w = &b->w[l];
        int rc = s.rc[l];
        if ((rc == SOK3_ESINGULAR || rc == SOK3_ENOCONV) && SOK3_F(uses_history_)(w, cont[l])) {
            /* the start from the history failed: the single step, which retries from the sweeps */
            SOK3_R pl[3] = {pi[0][l], pi[1][l], pi[2][l]};
            rc = SOK3_F(newton_step_)(sys, w, dt, pl, NULL, NEWTON_LS);
            if (rc == SOK3_OK)
                for (int i = 0; i < 3; ++i) pi[i][l] = pl[i];
        } else if (rc == SOK3_OK && (rc = s.next_rc[l]) == SOK3_OK) { /* commit_, its test done */
            const SOK3_R xl[3] = {s.x[0][l], s.x[1][l], s.x[2][l]}, nl[3] = {s.next[0][l], s.next[1][l], s.next[2][l]};
            for (int i = 0; i < 3; ++i) pi[i][l] = nl[i];
            SOK3_F(commit_state_)(sys, w, dt, xl, nl, s.iters[l], cont[l]);
        } else {
            w->failures += 1;
        }
        b->status[l] = rc;
    }
    return SOK3_OK;
}

/* ---- the walk: sok3_lewis_simo_batch_step nsteps times, its common case on the vectors ----
 * A stretch of steps in which every lane that steps continues its history with the default
 * predictor (the order-6 extrapolation of a full history) and converges: each lane's history is
 * held lane-minor (hx[p][i][l] is w->history[(head0_l + p) mod 6][i], so that all lanes share one
 * head), the prediction, the Newton iterations and the commit run on all lanes at once, and the
 * workspaces are written back when the stretch ends. Any other step (a lane that does not
 * continue, a history too short, another predictor, a step that fails or has to retry) is
 * sok3_lewis_simo_batch_step itself, from the workspaces as the stretch left them. Same bits as the
 * steps one by one: the same expressions in the same order (tests/test_batch.c). */
typedef struct {
    SOK3_R hx[6][3][LANES];
    SOK3_R keep[3][LANES]; /* Pi at the stretch's start: that of the lanes not stepped throughout */
    int head0[LANES], run[LANES];
    unsigned long steps[LANES], iters[LANES];
    int last[LANES];
} SOK3_F(batch_walk_);

/* Whether lane l's next step may go on the vectors: it steps, its settings are valid, and it
 * continues a full history with the paired order-6 extrapolation (predict_) */
static int SOK3_F(walk_lane_ok_)(const SOK3_F(sok3_lewis_simo_batch) * b, int l, SOK3_R dt, const SOK3_R (*pi)[LANES])
{
    const SOK3_SYSTEM *sys = b->sys[l];
    const SOK3_WS *w = &b->w[l];
    const SOK3_R pl[3] = {pi[0][l], pi[1][l], pi[2][l]};
    return SOK3_F(check_setup_)(sys, w, pl, NULL) == SOK3_OK && w->extrapolation == 6 && w->history_len == 6 &&
           SOK3_F(continues_)(sys, w, dt, pl);
}

/* The prediction (predict_'s paired extrapolation: 6 (x0 + x4) - 15 (x1 + x3) + 20 x2 - x5, x_j
 * the j-th last accepted x) of every lane from the lane-minor history at head h, into x; a lane
 * not stepped (run 0) computes from x = 0 (unused). */
SOK3_BATCH_CLONES
static void SOK3_F(walk_predict_)(const SOK3_R (*restrict hx)[3][LANES], int h, const int *restrict run,
                                  SOK3_R (*restrict x)[LANES])
{
    const SOK3_R(*x0)[LANES] = hx[h], (*x1)[LANES] = hx[(h + 5) % 6], (*x2)[LANES] = hx[(h + 4) % 6];
    const SOK3_R(*x3)[LANES] = hx[(h + 3) % 6], (*x4)[LANES] = hx[(h + 2) % 6], (*x5)[LANES] = hx[(h + 1) % 6];
    for (int i = 0; i < 3; ++i)
        SOK3_LANES
        for (int l = 0; l < LANES; ++l) {
            const SOK3_R e = 6 * (x0[i][l] + x4[i][l]) - 15 * (x1[i][l] + x3[i][l]) + 20 * x2[i][l] - x5[i][l];
            x[i][l] = run[l] ? e : 0;
        }
}

/* The commit of a step on the vectors: 0 if a lane that steps did not converge to a finite next
 * (then nothing is written), else its x into the history's slot h, Pi = next and the counts. */
SOK3_BATCH_CLONES
static int SOK3_F(walk_commit_)(const SOK3_F(batch_lanes_) * restrict s, SOK3_F(batch_walk_) * restrict v, int h,
                                SOK3_R (*restrict pi)[LANES])
{
    int all = 1;
    for (int l = 0; l < LANES; ++l) all &= (!v->run[l]) | ((s->rc[l] == SOK3_OK) & (s->next_rc[l] == SOK3_OK));
    if (!all) return 0;
    for (int i = 0; i < 3; ++i)
        SOK3_LANES
        for (int l = 0; l < LANES; ++l) {
            v->hx[h][i][l] = s->x[i][l]; /* a lane not stepped: never read (walk_write_back_) */
            pi[i][l] = SOK3_F(pick_)(v->run[l], s->next[i][l], v->keep[i][l]);
        }
    for (int l = 0; l < LANES; ++l) {
        v->steps[l] += (unsigned long)v->run[l];
        v->iters[l] += v->run[l] ? (unsigned long)s->iters[l] : 0;
        v->last[l] = v->run[l] ? s->iters[l] : v->last[l];
    }
    return 1;
}

/* The workspaces from a stretch's steps (commit_state_'s fields, as those steps left them) */
static void SOK3_F(walk_write_back_)(SOK3_F(sok3_lewis_simo_batch) * b, const SOK3_F(batch_walk_) * v, int h, SOK3_R dt,
                                     const SOK3_R (*pi)[LANES])
{
    for (int l = 0; l < LANES; ++l) {
        if (!v->run[l]) continue;
        SOK3_WS *w = &b->w[l];
        for (int p = 0; p < 6; ++p)
            for (int i = 0; i < 3; ++i) w->history[(v->head0[l] + p) % 6][i] = v->hx[p][i][l];
        w->history_head = (v->head0[l] + h) % 6;
        for (int i = 0; i < 3; ++i) w->history_pi[i] = pi[i][l];
        w->history_dt = dt;
        w->steps += v->steps[l];
        w->iterations += v->iters[l];
        w->last_iterations = v->last[l];
    }
}

int SOK3_F(sok3_lewis_simo_batch_walk)(SOK3_F(sok3_lewis_simo_batch) * b, SOK3_R dt, long nsteps, SOK3_R (*pi)[LANES],
                                       SOK3_R (*rows)[3][LANES])
{
    if (!b || !pi || !b->model || nsteps < 0) return SOK3_EINVAL;
    SOK3_F(batch_walk_) v;
    long k = 0;
    while (k < nsteps) {
        /* a stretch when every lane that steps may go on the vectors */
        int fast = 1, any = 0, kmax = 0;
        for (int l = 0; l < LANES; ++l) {
            v.run[l] = b->sys[l] && b->status[l] == SOK3_OK;
            if (v.run[l]) fast &= SOK3_F(walk_lane_ok_)(b, l, dt, (const SOK3_R(*)[LANES])pi);
            any |= v.run[l];
        }
        if (!any) { /* nothing steps: the rows are Pi as it is */
            for (; rows && k < nsteps; ++k) memcpy(rows[k], pi, sizeof rows[k]);
            break;
        }
        if (!fast) {
            SOK3_F(sok3_lewis_simo_batch_step)(b, dt, pi);
            if (rows) memcpy(rows[k], pi, sizeof rows[k]);
            ++k;
            continue;
        }
        SOK3_F(batch_lanes_) s;
        for (int l = 0; l < LANES; ++l) {
            const SOK3_WS *w = &b->w[l];
            v.head0[l] = v.run[l] ? w->history_head : 0;
            for (int i = 0; i < 3; ++i) v.keep[i][l] = pi[i][l];
            v.steps[l] = v.iters[l] = 0;
            v.last[l] = 0;
            for (int p = 0; p < 6; ++p)
                for (int i = 0; i < 3; ++i) v.hx[p][i][l] = v.run[l] ? w->history[(v.head0[l] + p) % 6][i] : 0;
            s.run[l] = v.run[l];
            s.maxit[l] = v.run[l] ? w->max_iter : 0;
            s.tol[l] = v.run[l] ? w->tol : 1;
            kmax = s.maxit[l] > kmax ? s.maxit[l] : kmax;
        }
        int h = 0;
        long m = 0; /* the stretch's steps */
        for (; k < nsteps; ++k, ++m) {
            SOK3_F(batch_numbers_)(dt, (const SOK3_R(*)[LANES])pi, &s);
            SOK3_F(walk_predict_)((const SOK3_R(*)[3][LANES])v.hx, h, v.run, s.x);
            SOK3_F(batch_newton_)(b, dt, kmax, &s);
            if (!SOK3_F(walk_commit_)(&s, &v, h == 5 ? 0 : h + 1, pi)) break; /* this step lane by lane */
            h = h == 5 ? 0 : h + 1;
            if (rows) memcpy(rows[k], pi, sizeof rows[k]);
        }
        if (m) SOK3_F(walk_write_back_)(b, &v, h, dt, (const SOK3_R(*)[LANES])pi);
        if (k < nsteps) { /* the step that ended the stretch, lane by lane */
            SOK3_F(sok3_lewis_simo_batch_step)(b, dt, pi);
            if (rows) memcpy(rows[k], pi, sizeof rows[k]);
            ++k;
        }
    }
    return SOK3_OK;
}

#undef LANES
#undef BFINITE_
