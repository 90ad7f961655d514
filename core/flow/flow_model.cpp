#include "core/flow/flow_model.h"

#include "core/flow/basic_flow_model.h"

namespace fs::flow {

struct FlowModel::Impl {
    BasicFlowModel<float> m;
};

static BasicWindowBatch<float> view(const WindowBatch& b) { return {b.batch, b.frames, b.poses, b.controls}; }

Result<FlowModel> FlowModel::create(const FlowConfig& config, uint64_t seed) {
    auto m = BasicFlowModel<float>::create(config, seed);
    if (!m) return m.error();
    return FlowModel(std::make_unique<Impl>(Impl{std::move(m).value()}));
}

FlowModel::FlowModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FlowModel::FlowModel(FlowModel&&) noexcept = default;
FlowModel& FlowModel::operator=(FlowModel&&) noexcept = default;
FlowModel::~FlowModel() = default;

const FlowConfig& FlowModel::config() const { return impl_->m.config(); }
int64_t FlowModel::num_trainable() const { return impl_->m.num_trainable(); }
std::vector<Parameter*> FlowModel::parameters() { return impl_->m.parameters(); }
Parameter* FlowModel::find(const std::string& name) { return impl_->m.find(name); }
void FlowModel::parameters_changed() { impl_->m.parameters_changed(); }
void FlowModel::zero_grad() { impl_->m.zero_grad(); }
void FlowModel::data_init(const WindowBatch& batch) { impl_->m.data_init(view(batch)); }
bool FlowModel::initialized() const { return impl_->m.initialized(); }
double FlowModel::nll(const WindowBatch& batch, bool accumulate_grad) { return impl_->m.nll(view(batch), accumulate_grad); }
void FlowModel::encode(const float* poses, const float* controls, int frames, float* z, float* log_p) const {
    impl_->m.encode(poses, controls, frames, z, log_p);
}
void FlowModel::synthesize(const float* z, int T, const float* init_poses, const float* controls, float* poses_out) const {
    impl_->m.synthesize(z, T, init_poses, controls, poses_out);
}
void FlowModel::set_thread_pool(ThreadPool* pool) { impl_->m.set_thread_pool(pool); }
BasicFlowModel<float>& FlowModel::basic() { return impl_->m; }
const BasicFlowModel<float>& FlowModel::basic() const { return impl_->m; }

}  // namespace fs::flow
