#include "core/flow/flow_model.h"

#include "core/flow/basic_flow_model.h"
#include "core/flow/isa.h"

#include <cassert>
#include <limits>
#include <string>

namespace fs::flow {

struct FlowModel::Impl {
    BasicFlowModel<float> m;
};

static BasicWindowBatch<float> view(const WindowBatch& b) { return {b.batch, b.frames, b.poses, b.controls, b.first_position}; }

Result<FlowModel> FlowModel::create(const FlowConfig& config, uint64_t seed) {
    auto m = BasicFlowModel<float>::create(config, seed);
    if (!m) return m.error();
    return FlowModel(std::make_unique<Impl>(Impl{std::move(m).value()}));
}

Result<FlowModel> FlowModel::clone() const {
    auto copy = create(config(), 0);
    if (!copy) return copy.error();
    const std::vector<const Parameter*> from = parameters();
    const std::vector<Parameter*> to = copy->parameters();
    assert(from.size() == to.size());
    for (size_t i = 0; i < from.size(); ++i) to[i]->value = from[i]->value;
    copy->parameters_changed();
    return copy;
}

FlowModel::FlowModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FlowModel::FlowModel(FlowModel&&) noexcept = default;
FlowModel& FlowModel::operator=(FlowModel&&) noexcept = default;
FlowModel::~FlowModel() = default;

const FlowConfig& FlowModel::config() const { return impl_->m.config(); }
int FlowModel::context() const { return impl_->m.config().context; }
int64_t FlowModel::num_trainable() const { return impl_->m.num_trainable(); }
std::vector<Parameter*> FlowModel::parameters() { return impl_->m.parameters(); }
std::vector<const Parameter*> FlowModel::parameters() const {
    const std::vector<Parameter*> p = impl_->m.parameters();
    return {p.begin(), p.end()};
}
Parameter* FlowModel::find(const std::string& name) { return impl_->m.find(name); }
void FlowModel::parameters_changed() { impl_->m.parameters_changed(); }
void FlowModel::zero_grad() { impl_->m.zero_grad(); }
static Status check_batch(const WindowBatch& b, int tau, const char* what) {
    if (b.batch < 1) return make_error(std::string("flow ") + what + ": the batch is empty");
    if (b.frames <= tau)
        return make_error(std::string("flow ") + what + ": windows of " + std::to_string(b.frames) +
                          " frames; the model needs more than the context (" + std::to_string(tau) + ")");
    if (!b.poses || !b.controls) return make_error(std::string("flow ") + what + ": no poses or controls");
    return ok_status();
}

Status FlowModel::data_init(const WindowBatch& batch) {
    if (Status st = check_batch(batch, context(), "data_init"); !st) return st;
    impl_->m.data_init(view(batch));
    return ok_status();
}
bool FlowModel::initialized() const { return impl_->m.initialized(); }
double FlowModel::nll(const WindowBatch& batch, bool accumulate_grad) {
    const bool valid = check_batch(batch, context(), "nll").ok();
    assert(valid && "FlowModel::nll: batch >= 1, frames > tau, poses and controls");
    if (!valid) return std::numeric_limits<double>::quiet_NaN();
    return impl_->m.nll(view(batch), accumulate_grad);
}
Status FlowModel::encode(const float* poses, const float* controls, int frames, float* z, float* log_p) const {
    if (Status st = check_batch({1, frames, poses, controls}, context(), "encode"); !st) return st;
    if (!z) return make_error("flow encode: no output for z");
    impl_->m.encode(poses, controls, frames, z, log_p);
    return ok_status();
}
Status FlowModel::synthesize(const float* z, int T, const float* init_poses, const float* controls,
                             float* poses_out) const {
    if (T < 0) return make_error("flow synthesize: negative frame count " + std::to_string(T));
    if (!init_poses || !controls || !poses_out || (T > 0 && !z))
        return make_error("flow synthesize: missing latents, initial poses, controls or output");
    impl_->m.synthesize(z, T, init_poses, controls, poses_out);
    return ok_status();
}
void FlowModel::set_thread_pool(ThreadPool* pool) { impl_->m.set_thread_pool(pool); }
ThreadPool* FlowModel::thread_pool() const { return impl_->m.thread_pool(); }
// Whether this model can run `precision` where `what` ("bf16 synthesis", "bf16 products")
// asks for it: bf16 needs the CPU's AVX512_BF16 and a configuration with a bf16 path.
Status FlowModel::check_precision(Precision precision, const std::string& what) const {
    if (precision != Precision::bf16) return ok_status();
    if (const char* why = bf16_unavailable_reason()) return make_error(what + ": " + why);
    if (config().kind() != ConditionerKind::wen2021)
        return make_error(what + ": only the wen2021 configuration has a bf16 path (this model is " + config().conditioner +
                          "); use fp32");
    return ok_status();
}
Status FlowModel::set_synthesis(const SynthesisOptions& options) {
    if (Status st = check_precision(options.precision, "bf16 synthesis"); !st) return st;
    impl_->m.set_synthesis(options);
    return ok_status();
}
Status FlowModel::set_batched_precision(Precision precision) {
    if (Status st = check_precision(precision, "bf16 products"); !st) return st;
    impl_->m.set_batched_precision(precision);
    return ok_status();
}
BasicFlowModel<float>& FlowModel::basic() { return impl_->m; }
const BasicFlowModel<float>& FlowModel::basic() const { return impl_->m; }

}  // namespace fs::flow
