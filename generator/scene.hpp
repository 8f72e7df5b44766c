// sok3gen: the scene file (scenes/*.toml), parsed and validated into exact values.
//
// A scene is one scenario: body, gains, initial state, run settings and the methods
// whose kernels the generator must emit (ARCHITECTURE.md, "The scene file").
// Every value is exact: TOML integers and strings are parsed exactly (GiNaC), a TOML
// float is read as the shortest decimal that round-trips (0.7 means 7/10).
#pragma once

#include <ginac/ginac.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace sok3 {

// A bad scene: what() is the whole one-line message "FILE: KEY: REASON".
struct scene_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Method names a scene may ask for (run.dynamics, run.attitude: runtime/include/sok3/methods.def;
// run.precision).
extern const std::vector<std::string> dynamics_names;
extern const std::vector<std::string> attitude_names;
extern const std::vector<std::string> precision_names;  // double, long_double, float128

struct scene {
    std::string path;         // as given on the command line (used in messages only)
    std::string text;         // the file's bytes (hashed into the banner)
    std::string name;         // a C identifier: the scene descriptor sok3_scene_<name>
    std::string model;        // the generated model it uses (default: name); scenes that share
                              // one must have the same body and gains (sok3gen checks)
    std::string description;  // may be empty
    GiNaC::ex inertia[3];     // I1 > I2 > I3 > 0, I_i + I_j >= I_k
    GiNaC::ex gains[3];       // eps_i of eq. (4); eps_i != 1
    GiNaC::ex pi0[3];         // initial body angular momentum
    GiNaC::ex attitude0[4];   // unit quaternion, scalar last (exactly normalised)
    GiNaC::ex dt;             // > 0
    GiNaC::ex t_end;          // > 0
    std::vector<std::string> dynamics;   // default {"lewis_simo"}; no duplicates
    std::vector<std::string> attitude;   // default {}; no duplicates
    std::vector<std::string> precision;  // always contains "double" first
};

// Parse and validate; throws scene_error on any problem.
scene load_scene(const std::string &path);

// The same for a file's bytes already read (path is used in messages only): load_scene after
// reading, and the entry point of fuzz/fuzz_scene.cpp.
scene parse_scene(const std::string &path, std::string text);

// An ensemble file (docs/scene-format.md, "The ensemble file"): samples drawn around a base scene.
// Each varied component is an offset x from the base value v: v + x, or v (1 + x) when relative.
struct distribution {
    std::string kind = "fixed";   // fixed, uniform (x in [lo, hi)), normal (mean 0, sd, truncated
                                  // to [lo, hi]), list (x one of `values`, each equally likely)
    bool relative = false;
    GiNaC::ex lo = 0, hi = 0, sd = 0;
    std::vector<GiNaC::ex> values;
};

struct ensemble {
    std::string path, text, name, description;
    scene base;                     // read from `base`, a path relative to the ensemble file
    long long samples = 0;          // 1 .. SOK3_MAX_SAMPLES (apps/sok3/scene_limits.h)
    long long seed = 0;             // >= 0
    distribution inertia[3], gains[3], pi0[3], attitude0[4];
    std::string dynamics;           // one of dynamics_names (default: the base scene's first)
    std::string attitude;           // one of attitude_names, or empty: none (default: the base's first)
    long long every = 1;            // output every `every` steps; t_end / dt must be a whole number of them
    std::vector<std::string> quantities;  // of ensemble_quantities, no duplicates
    GiNaC::ex target[4];            // the attitude the angle is measured to (unit; default attitude0)
    std::vector<GiNaC::ex> percentiles;   // in [0, 100], increasing
    bool write_samples = false;     // every sample's parameters and states: samples.csv and states.csv,
    std::string samples_format = "csv";  // or "hdf5": samples.h5
    bool write_final = true;        // every sample's final values: final.csv
};

// The quantities an ensemble may ask statistics of: pi1, pi2, pi3, angle (to the target, needs an
// attitude method), dH, dK (H/H0 - 1, K/K0 - 1 of each sample).
extern const std::vector<std::string> ensemble_quantities;

// Whether the file at path is an ensemble file: a TOML table with a top-level `base` key, or
// without one a table with keys only an ensemble has (samples, seed, vary, statistics, output) and
// none only a scene has (model, body, control, initial), so that load_ensemble reports the missing
// base; false for anything else (load_scene then reports what is wrong with it).
bool is_ensemble_file(const std::string &path);

// Parse and validate an ensemble file and its base scene; throws scene_error on any problem.
ensemble load_ensemble(const std::string &path);

// Parse one exact value (string or TOML number rendered as text). `where` is "FILE: KEY".
GiNaC::ex parse_exact(const std::string &text, const std::string &where);

}  // namespace sok3
