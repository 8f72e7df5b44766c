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
    for (int k = 1; k <= kmax; ++k) {
        b->model->ls_newton_batch(&b->par[0][0], &s->x[0][0], &s->p[0][0], dt, &s->y[0][0], &s->nx[0][0], s->det);
        int any = 0;
        for (int l = 0; l < LANES; ++l) {
            const SOK3_F(step_scales_) c = {0, s->xtol[l], s->target[l], b->k[l], b->gamma[l], s->k1[l], s->k2[l]};
            const SOK3_R xl[3] = {s->x[0][l], s->x[1][l], s->x[2][l]};
            const SOK3_R yl[4] = {s->y[0][l], s->y[1][l], s->y[2][l], s->y[3][l]};
            SOK3_R xnew[3];
            const int r = SOK3_F(ls_fused_outcome_)(&c, s->det[l], yl, xl, xnew);
            const int on = s->live[l], done = on & (r == SOK3_OK), iterate = on & (r == SOK3_LS_ITERATE);
            /* conditional stores, which GCC vectorises as masked stores (no copy of x and next) */
            if (done | iterate)
                for (int i = 0; i < 3; ++i) s->x[i][l] = xnew[i];
            if (done) {
                const SOK3_R nl[4] = {s->nx[0][l], s->nx[1][l], s->nx[2][l], s->nx[3][l]};
                for (int i = 0; i < 4; ++i) s->next[i][l] = nl[i];
                s->next_rc[l] = SOK3_F(next_ok_)(nl);
            }
            s->rc[l] = (on & !iterate) ? r : s->rc[l];
            s->iters[l] = on ? k : s->iters[l];
            s->live[l] = iterate & (k < s->maxit[l]);
            any |= s->live[l];
        }
        if (!any) break;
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

#undef LANES
#undef BFINITE_
