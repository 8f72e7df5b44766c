// sok3gen: scene file -> certified, specialised C kernels (and the parametric model).
//
//   sok3gen SCENE.toml -o DIR       kernels for one scene: DIR/sok3_<name>{.h,.c,_impl.h}, <name>.audit.md
//   sok3gen --parametric -o DIR     the parametric model (I, eps bound at run time)
//   sok3gen --resolve SCENE.toml    the validated scene as numbers only, on stdout (resolve.hpp)
//
// Exit status: 0 success; 2 bad input (scene, arguments, output folder), with one line on
// stderr; 1 a failed certificate or an internal error. Nothing is written unless everything
// succeeded: files are written to temporaries in DIR and renamed at the end.
#include "derive.hpp"
#include "emit.hpp"
#include "resolve.hpp"
#include "scene.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#ifndef SOK3_TEMPLATE_DIR
#define SOK3_TEMPLATE_DIR "templates"
#endif

namespace {

const char *const usage =
    "usage: sok3gen SCENE.toml -o DIR [--templates DIR]\n"
    "       sok3gen --parametric -o DIR [--templates DIR]\n"
    "       sok3gen --resolve SCENE.toml\n"
    "Derives the SO_K(3) kernels symbolically (GiNaC), certifies them and writes\n"
    "DIR/sok3_<name>.h, DIR/sok3_<name>.c, DIR/sok3_<name>_impl.h and DIR/<name>.audit.md.\n"
    "  -o DIR            output folder (created if missing)\n"
    "  --parametric      the parametric model: I and eps are run-time inputs\n"
    "  --resolve         validate the scene and print it as numbers only (hexadecimal\n"
    "                    doubles, docs/scene-format.md) on stdout, for sok3 run and info\n"
    "  --templates DIR   templates folder (default: ../share/sok3/templates next to this\n"
    "                    executable when installed, else " SOK3_TEMPLATE_DIR ")\n"
    "  --quiet           no summary line on stdout\n"
    "  --help, --version\n";

// The default templates folder: an installed sok3gen (PREFIX/bin/sok3gen) uses
// PREFIX/share/sok3/templates; otherwise (the build tree) the compile-time SOK3_TEMPLATE_DIR.
std::string default_template_dir()
{
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        std::string exe(buf, static_cast<size_t>(n));
        const size_t k = exe.rfind('/');
        if (k != std::string::npos) {
            const std::string dir = exe.substr(0, k) + "/../share/sok3/templates";
            if (access((dir + "/model.h.in").c_str(), R_OK) == 0) return dir;
        }
    }
    return SOK3_TEMPLATE_DIR;
}

struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string basename_of(const std::string &p)
{
    std::string s = p;
    while (s.size() > 1 && s.back() == '/') s.pop_back();
    size_t k = s.rfind('/');
    return k == std::string::npos ? s : s.substr(k + 1);
}

bool read_file(const std::string &path, std::string &out)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    std::ostringstream ss;
    ss << f.rdbuf();
    out = ss.str();
    return static_cast<bool>(f) || f.eof();
}

std::string fnv1a64(const std::string &data)
{
    unsigned long long h = 1469598103934665603ull;
    for (unsigned char c : data) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", h);
    return buf;
}

// mkdir -p (create), or without creating anything what mkdir -p would refuse, so that a bad -o
// fails before the derivation: a component that is not a folder, or a first missing component
// whose parent is not writable. Returns "" or the reason.
std::string prepare_folder(const std::string &dir, bool create)
{
    std::string partial = !dir.empty() && dir[0] == '/' ? "/" : "", parent = partial.empty() ? "." : "/";
    std::stringstream ss(dir);
    std::string part;
    while (std::getline(ss, part, '/')) {
        if (part.empty()) continue;
        partial += part;
        struct stat st;
        if (stat(partial.c_str(), &st) == 0) {
            if (!S_ISDIR(st.st_mode)) return "cannot create: " + partial + " is not a folder";
        } else if (!create) {
            return access(parent.c_str(), W_OK) == 0 ? "" : std::string("cannot create: ") + std::strerror(errno);
        } else if (mkdir(partial.c_str(), 0777) != 0) {
            return std::string("cannot create: ") + std::strerror(errno);
        }
        parent = partial;
        partial += "/";
    }
    if (access(dir.c_str(), W_OK) != 0) return std::string("not writable: ") + std::strerror(errno);
    return "";
}

struct output_file {
    std::string name, content;
};

// Write every file to a temporary in dir, then rename them all; on any failure remove the
// temporaries and report. Returns "" or the reason.
std::string write_all(const std::string &dir, const std::vector<output_file> &files)
{
    std::vector<std::string> temps;
    auto cleanup = [&] {
        for (const std::string &t : temps) std::remove(t.c_str());
    };
    for (const output_file &f : files) {
        const std::string tmp = dir + "/." + f.name + ".tmp";
        temps.push_back(tmp);
        std::FILE *fp = std::fopen(tmp.c_str(), "wb");
        if (!fp) {
            std::string why = std::strerror(errno);
            cleanup();
            return "cannot write " + f.name + ": " + why;
        }
        bool ok = std::fwrite(f.content.data(), 1, f.content.size(), fp) == f.content.size();
        ok = (std::fclose(fp) == 0) && ok;
        if (!ok) {
            cleanup();
            return "cannot write " + f.name;
        }
    }
    for (size_t i = 0; i < files.size(); ++i)
        if (std::rename(temps[i].c_str(), (dir + "/" + files[i].name).c_str()) != 0) {
            std::string why = std::strerror(errno);
            cleanup();
            return "cannot rename " + files[i].name + ": " + why;
        }
    return "";
}

int run(int argc, char **argv)
{
    std::string scene_path, out_dir, template_dir = default_template_dir();
    bool parametric = false, quiet = false, resolve = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::cout << usage;
            return 0;
        } else if (a == "--version") {
            std::cout << sok3::generator_version << "\n";
            return 0;
        } else if (a == "-o" || a == "--templates") {
            if (i + 1 >= argc) throw usage_error(a + ": missing folder argument");
            (a == "-o" ? out_dir : template_dir) = argv[++i];
        } else if (a == "--parametric") {
            parametric = true;
        } else if (a == "--resolve") {
            resolve = true;
        } else if (a == "--quiet") {
            quiet = true;
        } else if (!a.empty() && a[0] == '-') {
            throw usage_error(a + ": unknown option");
        } else if (scene_path.empty()) {
            scene_path = a;
        } else {
            throw usage_error(a + ": more than one scene file");
        }
    }
    if (resolve) {
        if (parametric || !out_dir.empty()) throw usage_error("--resolve takes a scene file only (no -o, no --parametric)");
        if (scene_path.empty()) throw usage_error("--resolve: a scene file is required");
        const sok3::scene sc = sok3::load_scene(scene_path);
        const std::string text = sok3::resolved_scene(sc, "sok3gen --resolve " + basename_of(scene_path));
        std::fwrite(text.data(), 1, text.size(), stdout);
        if (std::fflush(stdout) != 0 || std::ferror(stdout))
            throw usage_error(std::string("standard output: ") + std::strerror(errno));
        return 0;
    }
    if (out_dir.empty()) throw usage_error("-o DIR is required");
    if (parametric == !scene_path.empty())
        throw usage_error(parametric ? "--parametric takes no scene file" : "a scene file (or --parametric) is required");

    const auto t0 = std::chrono::steady_clock::now();
    std::map<std::string, std::string> templates;
    std::string hashed;
    for (const char *name : {"descriptor.c.in", "kernel.c.in", "model.c.in", "model.h.in", "model_impl.h.in"}) {
        std::string text;
        const std::string p = template_dir + "/" + name;
        if (!read_file(p, text)) throw usage_error(p + ": cannot read template: " + std::strerror(errno));
        templates[name] = text;
        hashed += std::string(name) + '\0' + text + '\0';
    }

    sok3::model_info info;
    sok3::scene sc;
    if (!parametric) sc = sok3::load_scene(scene_path);  // bad input fails before any work
    const std::string unusable = prepare_folder(out_dir, false);
    if (!unusable.empty()) throw usage_error(out_dir + ": output folder: " + unusable);
    sok3::derivation symbolic = sok3::derive();
    sok3::derivation d = symbolic;
    std::vector<sok3::certificate> certs = sok3::certify(symbolic);
    if (parametric) {
        info.name = "parametric";
        info.description = "Parametric model: I and eps are run-time inputs (bound once into par[])";
        info.parametric = true;
        info.command = "sok3gen --parametric -o " + basename_of(out_dir);
        info.dynamics = sok3::dynamics_names;
        info.attitude = sok3::attitude_names;
        info.precision = sok3::precision_names;
        hashed += "parametric";
    } else {
        info.name = sc.name;
        info.description = sc.description;
        info.command = "sok3gen " + basename_of(scene_path) + " -o " + basename_of(out_dir);
        info.dynamics = sc.dynamics;
        info.attitude = sc.attitude;
        info.precision = sc.precision;
        for (int i = 0; i < 3; ++i) info.pi0[i] = sc.pi0[i];
        for (int i = 0; i < 4; ++i) info.attitude0[i] = sc.attitude0[i];
        info.dt = sc.dt;
        info.t_end = sc.t_end;
        hashed += sc.text;
        d = sok3::specialise(symbolic, sc.inertia, sc.gains);
        std::vector<sok3::certificate> sc_certs = sok3::certify(d);
        for (size_t i = 0; i < certs.size(); ++i) certs[i].passed = certs[i].passed && sc_certs[i].passed;
    }
    for (const sok3::certificate &c : certs)
        if (!c.passed) {
            std::cerr << "sok3gen: " << info.name << ": certificate " << c.name << " failed: " << c.statement << " ("
                      << c.source << "); nothing written\n";
            return 1;
        }
    hashed += sok3::generator_version;
    info.input_hash = fnv1a64(hashed);
    sok3::emission e = sok3::emit_model(d, symbolic, certs, info, templates);

    const std::string why = prepare_folder(out_dir, true);
    if (!why.empty()) throw usage_error(out_dir + ": output folder: " + why);
    const std::string werr = write_all(out_dir, {{"sok3_" + info.name + ".h", e.header},
                                                 {"sok3_" + info.name + ".c", e.source},
                                                 {"sok3_" + info.name + "_impl.h", e.impl},
                                                 {info.name + ".audit.md", e.audit}});
    if (!werr.empty()) throw usage_error(out_dir + ": output folder: " + werr);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet) {
        long tree = 0, cse = 0;
        for (const auto &kv : e.ops) {
            tree += kv.second.tree;
            cse += kv.second.cse;
        }
        std::printf("%s: %zu kernels, %zu certificates passed, operations %ld as trees -> %ld after CSE, %.2f s\n",
                    info.name.c_str(), e.ops.size(), certs.size(), tree, cse, secs);
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv)
{
    try {
        return run(argc, argv);
    } catch (const sok3::scene_error &e) {
        std::cerr << e.what() << "\n";
        return 2;
    } catch (const usage_error &e) {
        std::cerr << "sok3gen: " << e.what() << "\n";
        return 2;
    } catch (const std::exception &e) {
        std::cerr << "sok3gen: internal error: " << e.what() << "\n";
        return 1;
    }
}
