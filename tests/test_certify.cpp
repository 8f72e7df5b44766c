// The certificates catch what they certify: a derivation corrupted in one quantity fails the
// certificate of that quantity (and the uncorrupted derivation passes every one). The check is
// sok3gen's own certify() (generator/certify.cpp), called in process on the symbolic derivation;
// that a failed certificate makes sok3gen exit 1 and write nothing is tested in test_regenerate.
#include <criterion/criterion.h>

#include <functional>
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
