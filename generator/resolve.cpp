// sok3gen --resolve (resolve.hpp).
#include "resolve.hpp"

#include "digits.hpp"

#include <cln/float.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sok3 {

namespace {

std::string hex(double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", v);
    return buf;
}

std::string hex_list(const GiNaC::ex *v, int n, const std::string &where)
{
    std::string s;
    for (int i = 0; i < n; ++i) s += (i ? " " : "") + hex(nearest_double(v[i], where));
    return s;
}

std::string word_list(const std::vector<std::string> &words)
{
    std::string s;
    for (const std::string &w : words) s += (s.empty() ? "" : " ") + w;
    return s;
}

// One line of printable text: backslash, newline, carriage return and tab as `\\`, `\n`, `\r`,
// `\t`, every other control byte as `\xNN` (apps/sok3/resolved.c reads them back).
std::string escaped(const std::string &text)
{
    std::string s;
    for (char c : text) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (c == '\\') s += "\\\\";
        else if (c == '\n') s += "\\n";
        else if (c == '\r') s += "\\r";
        else if (c == '\t') s += "\\t";
        else if (u < 0x20 || u == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", u);
            s += buf;
        } else s += c;
    }
    return s;
}

}  // namespace

double nearest_double(const GiNaC::ex &value, const std::string &where)
{
    GiNaC::numeric n;
    if (GiNaC::is_a<GiNaC::numeric>(value) && GiNaC::ex_to<GiNaC::numeric>(value).is_rational()) {
        n = GiNaC::ex_to<GiNaC::numeric>(value);
    } else {
        // 60 digits: the result differs from rounding the exact value only when that value lies
        // within 1e-60 (relative) of a midpoint between two doubles.
        const digits_guard guard(60);
        const GiNaC::ex v = value.evalf();
        if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
            throw scene_error(where + ": not a real number");
        n = GiNaC::ex_to<GiNaC::numeric>(v);
    }
    const double d = cln::double_approx(cln::the<cln::cl_R>(n.to_cl_N()));  // rounds to nearest
    if (!std::isfinite(d)) throw scene_error(where + ": beyond the double range");
    if (d == 0 && !n.is_zero()) throw scene_error(where + ": rounds to zero in double");
    return d;
}

std::string resolved_scene(const scene &sc, const std::string &command)
{
    const std::string at = sc.path + ": ";
    std::string s = "# sok3 resolved scene, written by " + command + "\n";
    s += "# Numbers: C99 hexadecimal floats, each the double nearest the scene's exact value.\n";
    s += "format = 1\n";
    s += "name = " + sc.name + "\n";
    s += "model = " + sc.model + "\n";
    s += "description = " + escaped(sc.description) + "\n";
    s += "inertia = " + hex_list(sc.inertia, 3, at + "body.inertia") + "\n";
    s += "gains = " + hex_list(sc.gains, 3, at + "control.gains") + "\n";
    s += "pi0 = " + hex_list(sc.pi0, 3, at + "initial.pi") + "\n";
    s += "attitude0 = " + hex_list(sc.attitude0, 4, at + "initial.attitude") + "\n";
    s += "dt = " + hex(nearest_double(sc.dt, at + "run.dt")) + "\n";
    s += "t_end = " + hex(nearest_double(sc.t_end, at + "run.t_end")) + "\n";
    // t_end / dt, exactly: a whole number of steps or none.
    const GiNaC::ex steps = (sc.t_end / sc.dt).normal();
    // ... that the reader's long long holds (t_end = 1e300, dt = 1e-300: no count is written)
    if (GiNaC::is_a<GiNaC::numeric>(steps) && GiNaC::ex_to<GiNaC::numeric>(steps).is_pos_integer() &&
        GiNaC::ex_to<GiNaC::numeric>(steps) <= GiNaC::numeric("9223372036854775807"))
    {
        std::ostringstream n;
        n << steps;
        s += "steps = " + n.str() + "\n";
    }
    s += "dynamics = " + word_list(sc.dynamics) + "\n";
    s += "attitude = " + word_list(sc.attitude) + "\n";
    s += "precision = " + word_list(sc.precision) + "\n";
    return s;
}

namespace {

// One component's distribution as a line: KIND absolute|relative [lo hi] [sd] [n v1 .. vn].
std::string spec(const distribution &d, const std::string &where)
{
    std::string s = d.kind + (d.relative ? " relative" : " absolute");
    if (d.kind == "uniform" || d.kind == "normal")
        s += " " + hex(nearest_double(d.lo, where + ".lo")) + " " + hex(nearest_double(d.hi, where + ".hi"));
    if (d.kind == "normal") s += " " + hex(nearest_double(d.sd, where + ".sd"));
    if (d.kind == "list") {
        s += " " + std::to_string(d.values.size());
        for (std::size_t i = 0; i < d.values.size(); ++i)
            s += " " + hex(nearest_double(d.values[i], where + ".values[" + std::to_string(i) + "]"));
    }
    return s;
}

}  // namespace

std::string resolved_ensemble(const ensemble &e, const std::string &command)
{
    const std::string at = e.path + ": ";
    std::string s = resolved_scene(e.base, command);
    s += "# sok3 resolved ensemble\n";
    s += "ensemble.format = 1\n";
    s += "ensemble.name = " + e.name + "\n";
    s += "ensemble.description = " + escaped(e.description) + "\n";
    s += "ensemble.samples = " + std::to_string(e.samples) + "\n";
    s += "ensemble.seed = " + std::to_string(e.seed) + "\n";
    const struct {
        const char *name;
        const distribution *d;
        int n;
    } vary[] = {{"inertia", e.inertia, 3}, {"gains", e.gains, 3}, {"pi", e.pi0, 3}, {"attitude", e.attitude0, 4}};
    for (const auto &v : vary)
        for (int i = 0; i < v.n; ++i)
            s += std::string("ensemble.vary.") + v.name + "." + std::to_string(i + 1) + " = " +
                 spec(v.d[i], at + "vary." + v.name + "[" + std::to_string(i) + "]") + "\n";
    s += "ensemble.dynamics = " + e.dynamics + "\n";
    s += "ensemble.attitude = " + (e.attitude.empty() ? std::string("none") : e.attitude) + "\n";
    s += "ensemble.every = " + std::to_string(e.every) + "\n";
    s += "ensemble.quantities = " + word_list(e.quantities) + "\n";
    s += "ensemble.target = " + hex_list(e.target, 4, at + "statistics.target") + "\n";
    std::string p;
    for (std::size_t i = 0; i < e.percentiles.size(); ++i)
        p += (i ? " " : "") + hex(nearest_double(e.percentiles[i], at + "statistics.percentiles"));
    s += "ensemble.percentiles = " + p + "\n";
    s += std::string("ensemble.write_samples = ") + (e.write_samples ? "1" : "0") + "\n";
    s += "ensemble.samples_format = " + e.samples_format + "\n";
    s += std::string("ensemble.write_final = ") + (e.write_final ? "1" : "0") + "\n";
    return s;
}

}  // namespace sok3
