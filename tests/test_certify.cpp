// The certificates catch what they certify: a derivation corrupted in one quantity fails the
// certificate of that quantity (and the uncorrupted derivation passes every one). The check is
// sok3gen's own certify() (generator/certify.cpp), called in process on the symbolic derivation;
// that a failed certificate makes sok3gen exit 1 and write nothing is tested in test_regenerate.
#include <criterion/criterion.h>

#include <functional>
#include <utility>
#include <string>
#include <vector>

#include "derive.hpp"

namespace {

const sok3::derivation &symbolic()
{
    static const sok3::derivation d = sok3::derive();
    return d;
}

bool passes(const std::vector<sok3::certificate> &certs, const std::string &name)
{
    for (const sok3::certificate &c : certs)
        if (c.name == name) return c.passed;
    cr_assert_fail("no certificate named %s", name.c_str());
    return false;
}

void expect_caught(const std::function<void(sok3::derivation &)> &corrupt, const std::string &certificate)
{
    sok3::derivation d = symbolic();
    corrupt(d);
    const std::vector<sok3::certificate> certs = sok3::certify(d);
    cr_expect(!passes(certs, certificate), "the corrupted derivation passed %s", certificate.c_str());
}

}  // namespace

TestSuite(certify, .timeout = 300);

Test(certify, the_derivation_passes_every_certificate)
{
    const std::vector<sok3::certificate> certs = sok3::certify(symbolic());
    cr_assert_geq(certs.size(), 20u);
    for (const sok3::certificate &c : certs) cr_expect(c.passed, "%s failed: %s", c.name.c_str(), c.statement.c_str());
}

Test(certify, a_wrong_rhs_sign_fails_its_certificate)
{
    expect_caught([](sok3::derivation &d) { d.rhs = d.rhs.mul_scalar(-1); }, "rhs_is_forced_euler");
}

Test(certify, a_wrong_jacobian_entry_fails_its_certificate)
{
    expect_caught([](sok3::derivation &d) { d.ls_df(0, 0) += sok3::model_symbols::get().x[0]; },
                  "ls_jacobian_is_derivative");
}

Test(certify, cay_in_place_of_c_fails_its_certificate)
{
    expect_caught([](sok3::derivation &d) { d.cminus_num = d.cayley_num; }, "c_is_inverse_of_cayley");
}

// The exact flow (MATH 2b): a corrupted closed form or map fails its certificate, for the
// parametric forms and for a scene's.
Test(certify, a_wrong_lambda_in_the_closed_form_fails_its_certificate)
{
    expect_caught([](sok3::derivation &d) { d.flow.forms[1].pos.lambda2 *= 2; }, "exact_flow_solves_ode");
}

Test(certify, sn_and_cn_on_swapped_axes_fail_their_certificate)
{
    expect_caught([](sok3::derivation &d) { std::swap(d.flow.forms[2].neg.sn, d.flow.forms[2].neg.cn); },
                  "exact_flow_swapped_solves_ode");
}

Test(certify, a_wrong_map_entry_fails_its_certificate)
{
    expect_caught([](sok3::derivation &d) { d.flow.forms[0].map(1, 0) *= -1; }, "exact_flow_map_is_h_k");
}

namespace {

sok3::derivation scene(const char *i1, const char *i2, const char *i3, const char *e1, const char *e2, const char *e3)
{
    const GiNaC::ex inertia[3] = {GiNaC::numeric(i1), GiNaC::numeric(i2), GiNaC::numeric(i3)};
    const GiNaC::ex gains[3] = {GiNaC::numeric(e1), GiNaC::numeric(e2), GiNaC::numeric(e3)};
    return sok3::specialise(symbolic(), inertia, gains);
}

}  // namespace

Test(certify, the_exact_flow_classifies_by_the_signs_of_b)
{
    // paper_s4: b = (15/14, -3/2, -12/7), so o = 1, sigma = 1, and D = 7/9 (K + 4 H) = 7/9 L (MATH 1d).
    const sok3::derivation paper = scene("1", "7/10", "2/5", "0", "0", "5");
    cr_assert_eq(paper.flow.kind, sok3::exact_flow::bounded);
    cr_assert_eq(paper.flow.forms.size(), 1u);
    const sok3::exact_form &f = paper.flow.forms[0];
    cr_expect(f.o == 0 && f.p == 1 && f.q == 2 && f.sigma == 1, "paper_s4: o, p, q = %u, %u, %u", f.o, f.p, f.q);
    cr_expect(f.sep_h == GiNaC::numeric(28, 9) && f.sep_k == GiNaC::numeric(7, 9), "paper_s4: D is not 7/9 (K + 4 H)");
    // The free body: b = a = (15/14, -3/2, 3/7), o = 2 (the intermediate axis), sigma = -1.
    const sok3::derivation free = scene("1", "7/10", "2/5", "0", "0", "0");
    cr_assert_eq(free.flow.kind, sok3::exact_flow::bounded);
    const sok3::exact_form &g = free.flow.forms[0];
    cr_expect(g.o == 1 && g.p == 0 && g.q == 2 && g.sigma == -1, "free body: o, p, q = %u, %u, %u", g.o, g.p, g.q);
    // eps2 = 2: eb = (1, -1, 1), b = (15/14, 3/2, 3/7), one sign: case b, and the certificates of
    // the closed form do not apply to it (they pass, with a note).
    const sok3::derivation up = scene("1", "7/10", "2/5", "0", "2", "0");
    cr_expect_eq(up.flow.kind, sok3::exact_flow::blow_up);
    cr_expect(up.flow.forms.empty() && up.flow.sigma == 1);
    bool noted = false;
    for (const sok3::certificate &c : sok3::certify(up)) {
        cr_expect(c.passed, "%s failed for a case b scene", c.name.c_str());
        if (c.name == "exact_flow_solves_ode") noted = !c.note.empty();
    }
    cr_expect(noted, "case b: exact_flow_solves_ode has no note");
    // I1 = I2: a3 = 0, so b3 = 0: case c.
    const sok3::derivation flat = scene("1", "1", "1/2", "0", "0", "0");
    cr_expect_eq(flat.flow.kind, sok3::exact_flow::degenerate);
    cr_expect(flat.flow.zero == std::vector<unsigned>{2});
}

Test(certify, a_wrong_sign_in_a_scenes_map_fails_its_certificate)
{
    sok3::derivation d = scene("1", "7/10", "2/5", "0", "0", "5");
    d.flow.forms[0].map(0, 0) *= -1;
    cr_expect(!passes(sok3::certify(d), "exact_flow_map_is_h_k"), "the corrupted scene map passed");
}
