// Order of convergence of the steppers against the independent high-precision reference
// (reference/taylor.cpp: Taylor series in CLN at 40 digits; it shares no code with the kernels).
//
// The error is the paper's (53): the maximum over the output times t = k/8 in [0, T] of
// |pi(t) - pi_ref(t)|. For a sequence of step sizes halving from 2^-5, the observed order
// log2(e(dt)/e(dt/2)) of a second-order method must be within 0.05 of 2.
#include <criterion/criterion.h>

#include <cln/real.h>

#include <cmath>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "scene.hpp"
#include "taylor.hpp"

extern "C" {
#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3/stepper.h"
#include "sok3_parametric.h"
}

namespace {

struct reference_grid {
    std::vector<std::array<double, 3>> pi;  // at t = k/8
};

reference_grid reference_for(const std::string &scene, int n_out)
{
    sok3::scene sc = sok3::load_scene(std::string(SOK3_SOURCE_DIR) + "/scenes/" + scene + ".toml");
    std::vector<cln::cl_RA> times;
    for (int k = 0; k <= n_out; ++k) times.push_back(cln::cl_RA(k) / 8);
    std::vector<sok3ref::state> st = sok3ref::integrate(sc.inertia, sc.gains, sc.pi0, sc.attitude0, times, 40);
    reference_grid g;
    for (const sok3ref::state &s : st)
        g.pi.push_back({cln::double_approx(s.pi[0]), cln::double_approx(s.pi[1]), cln::double_approx(s.pi[2])});
    return g;
}

// The error (53) of stepper st on system sys from pi0 at step dt.
double error53(const sok3_system *sys, const double pi0[3], const sok3_stepper *st, int full, double dt,
               const reference_grid &ref)
{
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.full_newton = full;
    double pi[3] = {pi0[0], pi0[1], pi0[2]}, err = 0;
    const long every = std::lround(0.125 / dt), n = every * static_cast<long>(ref.pi.size() - 1);
    for (long s = 1; s <= n; ++s) {
        cr_assert_eq(st->step(sys, &w, dt, pi, nullptr), SOK3_OK, "step %ld failed at dt %g", s, dt);
        if (s % every == 0) {
            const std::array<double, 3> &r = ref.pi[static_cast<size_t>(s / every)];
            err = std::fmax(err, std::sqrt((pi[0] - r[0]) * (pi[0] - r[0]) + (pi[1] - r[1]) * (pi[1] - r[1]) +
                                           (pi[2] - r[2]) * (pi[2] - r[2])));
        }
    }
    return err;
}

void expect_order_two(const char *label, const sok3_system *sys, const double pi0[3], const sok3_stepper *st, int full,
                      const reference_grid &ref)
{
    std::vector<double> errs;
    for (int e = 5; e <= 9; ++e) errs.push_back(error53(sys, pi0, st, full, std::ldexp(1.0, -e), ref));
    for (size_t i = 0; i + 1 < errs.size(); ++i) {
        const double p = std::log2(errs[i] / errs[i + 1]);
        std::fprintf(stderr, "  %-34s dt 2^-%zu: error %.4e, observed order %.4f\n", label, i + 5, errs[i], p);
        cr_expect(std::fabs(p - 2) <= 0.05, "%s: observed order %.4f between dt = 2^-%zu and 2^-%zu", label, p, i + 5,
                  i + 6);
    }
    std::fprintf(stderr, "  %-34s dt 2^-9: error %.4e\n", label, errs.back());
}

const sok3_scene *scene(const char *name)
{
    const sok3_scene *sc = sok3_scene_find(name);
    cr_assert_not_null(sc, "%s not compiled in", name);
    return sc;
}

}  // namespace

TestSuite(order, .timeout = 300);

Test(order, lewis_simo_is_second_order_on_the_paper_scene)
{
    const reference_grid ref = reference_for("paper_s4", 240);  // [0, 30]
    const sok3_scene *sc = scene("paper_s4");
    expect_order_two("paper_s4 lewis_simo", sc->system, sc->pi0, &sok3_lewis_simo, 0, ref);
}

Test(order, munthe_kaas_is_second_order_on_the_paper_scene)
{
    const reference_grid ref = reference_for("paper_s4", 240);
    const sok3_scene *sc = scene("paper_s4");
    expect_order_two("paper_s4 munthe_kaas simplified", sc->system, sc->pi0, &sok3_munthe_kaas, 0, ref);
    expect_order_two("paper_s4 munthe_kaas full", sc->system, sc->pi0, &sok3_munthe_kaas, 1, ref);
}

Test(order, lewis_simo_is_second_order_for_every_scene)
{
    for (size_t i = 0; i < sok3_nscenes; ++i) {
        const sok3_scene *sc = sok3_scenes[i];
        const reference_grid ref = reference_for(sc->name, 80);  // [0, 10]
        expect_order_two((std::string(sc->name) + " lewis_simo").c_str(), sc->system, sc->pi0, &sok3_lewis_simo, 0, ref);
    }
}

Test(order, parametric_lewis_simo_is_second_order)
{
    const sok3_scene *spec = scene("three_gains");
    sok3_system sys;
    std::vector<double> par(sok3_parametric.npar);
    cr_assert_eq(sok3_system_bind(&sys, &sok3_parametric, spec->system->inertia, spec->system->gains, par.data(), par.size()),
                 SOK3_OK);
    const reference_grid ref = reference_for("three_gains", 80);
    expect_order_two("three_gains parametric lewis_simo", &sys, spec->pi0, &sok3_lewis_simo, 0, ref);
}
