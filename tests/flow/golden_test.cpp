// The C++ flow against the PyTorch peer's golden sets: weights loaded by state_dict name,
// z and log p matched to 1e-4, the inverse run back to x, synthesis reproducing the clip.
//
// compact: ../shared/bench/peer_torch/golden/compact (shipped). wen2021 (K = 2, --tiny):
// generated into a temporary folder with golden.py when /usr/bin/python3 has torch.
// With FLOWSTYLE_GOLDEN_OUT=DIR set, the outputs are also written as .npy for
// golden_check.py (DIR/compact, DIR/wen2021).
#include "core/common/npy.h"
#include "core/flow/basic_flow_model.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

using namespace fs;
using namespace fs::flow;
namespace stdfs = std::filesystem;

namespace {

struct Golden {
    std::string dir;
    nlohmann::json meta;
    NpyArray get(const std::string& group, const std::string& name) const {
        auto r = read_npy(dir + "/" + meta[group][name]["file"].get<std::string>());
        REQUIRE(r.ok());
        return r.value();
    }
    bool has(const std::string& group, const std::string& name) const { return meta[group].contains(name); }
};

Golden load_golden(const std::string& dir) {
    Golden g;
    g.dir = dir;
    std::ifstream in(dir + "/weights.json");
    REQUIRE(in.good());
    in >> g.meta;
    return g;
}

BasicFlowModel<float> model_from(const Golden& g) {
    auto cfg = FlowConfig::named(g.meta["config"].get<std::string>());
    REQUIRE(cfg.ok());
    FlowConfig c = cfg.value();
    c.steps = g.meta["K"].get<int>();
    auto m = BasicFlowModel<float>::create(c, 1);
    REQUIRE(m.ok());
    BasicFlowModel<float> model = std::move(m).value();
    int loaded = 0;
    for (auto it = g.meta["tensors"].begin(); it != g.meta["tensors"].end(); ++it) {
        Parameter* p = model.find(it.key());
        INFO("tensor " << it.key());
        REQUIRE(p != nullptr);
        auto a = read_npy(g.dir + "/" + it.value()["file"].get<std::string>());
        REQUIRE(a.ok());
        auto v = a.value().to_f32();
        REQUIRE(v.size() == p->value.size());
        p->value = v;
        ++loaded;
    }
    // every parameter of ours is in the golden set, and vice versa
    REQUIRE(loaded == static_cast<int>(model.parameters().size()));
    model.parameters_changed();
    return model;
}

double max_abs(const std::vector<float>& a, const std::vector<double>& b) {
    REQUIRE(a.size() == b.size());
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(double(a[i]) - b[i]));
    return m;
}

void maybe_write(const std::string& sub, const std::string& name, const std::vector<int64_t>& shape,
                 const std::vector<float>& v) {
    const char* out = std::getenv("FLOWSTYLE_GOLDEN_OUT");
    if (!out) return;
    const std::string d = std::string(out) + "/" + sub;
    stdfs::create_directories(d);
    std::vector<double> dv(v.begin(), v.end());
    REQUIRE(write_npy(d + "/" + name + ".npy", shape, dv.data()).ok());
}

std::vector<float> logp_of(const std::vector<float>& z, const std::vector<double>& ld) {
    std::vector<float> lp(ld.size());
    for (size_t i = 0; i < ld.size(); ++i) {
        double zz = 0;
        for (int j = 0; j < kD; ++j) zz += double(z[i * kD + j]) * double(z[i * kD + j]);
        lp[i] = float(-0.5 * zz - 0.5 * kD * std::log(2 * M_PI) + ld[i]);
    }
    return lp;
}

// Checks shared by both configurations: windows (B x N), their z/logdet/logp/x_inv, the clip.
void check_golden(const Golden& g, BasicFlowModel<float>& m, const std::vector<float>& poses,
                  const std::vector<float>& controls, int B, int N, const std::string& tag) {
    const int Tn = N - m.config().context;
    BasicWindowBatch<float> b{B, N, poses.data(), controls.data()};
    std::vector<float> z(size_t(B) * Tn * kD);
    std::vector<double> ld(size_t(B) * Tn);
    m.forward_rows(b, z.data(), ld.data());
    const auto lp = logp_of(z, ld);
    const double ez = max_abs(z, g.get("outputs", "z").to_f64());
    const double elp = max_abs(lp, g.get("outputs", "logp").to_f64());
    std::vector<float> ldf(ld.begin(), ld.end());
    const double eld = max_abs(ldf, g.get("outputs", "logdet").to_f64());
    WARN(tag << ": max|dz| " << ez << ", max|dlogp| " << elp << ", max|dlogdet| " << eld);
    CHECK(ez < 1e-4);
    CHECK(elp < 1e-4);
    CHECK(eld < 1e-4);
    std::vector<int64_t> zshape = tag == "compact" ? std::vector<int64_t>{B, kD} : std::vector<int64_t>{B, Tn, kD};
    std::vector<int64_t> fshape = tag == "compact" ? std::vector<int64_t>{B} : std::vector<int64_t>{B, Tn};
    maybe_write(tag, "z", zshape, z);
    maybe_write(tag, "logp", fshape, lp);
    maybe_write(tag, "logdet", fshape, ldf);

    // inverse with the same teacher-forced context, from the golden z
    const auto zg = g.get("outputs", "z").to_f32();
    std::vector<float> xi(z.size());
    m.inverse_rows(b, zg.data(), xi.data());
    const double exi = max_abs(xi, g.get("outputs", "x_inv").to_f64());
    WARN(tag << ": max|dx_inv| " << exi);
    CHECK(exi < 1e-4);
    maybe_write(tag, "x_inv", zshape, xi);

    if (g.has("outputs", "synth_x")) {
        std::vector<float> sx(size_t(B) * N * kD);
        for (int w = 0; w < B; ++w)
            m.synthesize(zg.data() + size_t(w) * Tn * kD, Tn, poses.data() + size_t(w) * N * kD,
                         controls.data() + size_t(w) * N * kDC, sx.data() + size_t(w) * N * kD);
        const double es = max_abs(sx, g.get("outputs", "synth_x").to_f64());
        WARN(tag << ": max|dsynth_x| " << es);
        CHECK(es < 1e-3);
        maybe_write(tag, "synth_x", {B, N, kD}, sx);
    }

    // the 40-frame clip: encode, log p, synthesis from its z
    const auto cx = g.get("inputs", "clip_x").to_f32();
    const auto cc = g.get("inputs", "clip_c").to_f32();
    const int CN = static_cast<int>(cx.size() / kD), CT = CN - m.config().context;
    std::vector<float> cz(size_t(CT) * kD);
    std::vector<float> clp(static_cast<size_t>(CT));
    m.encode(cx.data(), cc.data(), CN, cz.data(), clp.data());
    const double ecz = max_abs(cz, g.get("outputs", "clip_z").to_f64());
    const double eclp = max_abs(clp, g.get("outputs", "clip_logp").to_f64());
    WARN(tag << ": clip max|dz| " << ecz << ", max|dlogp| " << eclp);
    CHECK(ecz < 1e-4);
    CHECK(eclp < 1e-4);
    maybe_write(tag, "clip_z", {1, CT, kD}, cz);
    maybe_write(tag, "clip_logp", {1, CT}, clp);
    const auto czg = g.get("outputs", "clip_z").to_f32();
    std::vector<float> cs(size_t(CN) * kD);
    m.synthesize(czg.data(), CT, cx.data(), cc.data(), cs.data());
    const double ecs = max_abs(cs, g.get("outputs", "clip_synth").to_f64());
    WARN(tag << ": clip max|dsynth| " << ecs << " (float32 error grows along the generated frames)");
    CHECK(ecs < 2e-3);
    maybe_write(tag, "clip_synth", {1, CN, kD}, cs);
}

}  // namespace

TEST_CASE("compact matches the peer's golden set", "[flow][golden]") {
    const std::string dir = std::string(FLOWSTYLE_SHARED_DIR) + "/bench/peer_torch/golden/compact";
    if (!stdfs::exists(dir + "/weights.json")) {
        WARN("no golden set at " << dir << ": skipped");
        return;
    }
    Golden g = load_golden(dir);
    auto m = model_from(g);
    const auto x = g.get("inputs", "x").to_f32();
    const auto cx = g.get("inputs", "ctx_x").to_f32();
    const auto cc = g.get("inputs", "ctx_c").to_f32();
    const int tau = m.config().context, B = static_cast<int>(x.size() / kD), N = tau + 1;
    std::vector<float> poses(size_t(B) * N * kD), controls(size_t(B) * N * kDC);
    for (int w = 0; w < B; ++w) {
        std::copy_n(cx.data() + size_t(w) * tau * kD, tau * kD, poses.data() + size_t(w) * N * kD);
        std::copy_n(x.data() + size_t(w) * kD, kD, poses.data() + (size_t(w) * N + tau) * kD);
        std::copy_n(cc.data() + size_t(w) * N * kDC, N * kDC, controls.data() + size_t(w) * N * kDC);
    }
    // the dense LU weights agree with the golden derived ones
    check_golden(g, m, poses, controls, B, N, "compact");
}

TEST_CASE("wen2021 matches the peer's golden set (K = 2)", "[flow][golden]") {
    const std::string py = "/usr/bin/python3";
    const std::string peer = std::string(FLOWSTYLE_SHARED_DIR) + "/bench/peer_torch";
    if (!stdfs::exists(py) || !stdfs::exists(peer + "/golden.py") ||
        std::system((py + " -c 'import torch' >/dev/null 2>&1").c_str()) != 0) {
        WARN("no /usr/bin/python3 with torch, or no peer: wen2021 golden check skipped");
        return;
    }
    // Generated once per machine into the temp folder (45 MB, about 20 s).
    const std::string dir = (stdfs::temp_directory_path() / "flowstyle-golden-wen2021-seed0").string();
    if (!stdfs::exists(dir + "/weights.json")) {
        const std::string cmd = "cd '" + peer + "' && " + py + " golden.py --config wen2021 --seed 0 --tiny --out '" +
                                dir + ".tmp' >/dev/null && rm -rf '" + dir + "' && mv '" + dir + ".tmp' '" + dir + "'";
        REQUIRE(std::system(cmd.c_str()) == 0);
    }
    Golden g = load_golden(dir);
    auto m = model_from(g);
    const auto xs = g.get("inputs", "x_seq").to_f32();
    const auto cs = g.get("inputs", "control").to_f32();
    const int N = m.config().context + g.meta["window"].get<int>(), B = static_cast<int>(xs.size() / (size_t(N) * kD));
    check_golden(g, m, xs, cs, B, N, "wen2021");
}
