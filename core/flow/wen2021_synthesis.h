// Wen2021Synthesis: batch-1 autoregressive synthesis (the flow's inverse, frame after
// frame) for the `wen2021` conditioner, streaming packed weights over all the cores.
//
// One frame inverts K couplings in sequence; each runs the Transformer on one new token
// against the key/value rings of the last W tokens (as Wen2021Conditioner::cached_step),
// reading every one of the ~85 M weights once: the frame is bound by the memory's read
// bandwidth, not by arithmetic. So:
// - the weights are packed once (PackedGemv: each 32-column block one contiguous run, fp32
//   or bf16 with half the bytes); BasicFlowModel packs again after parameters_changed();
// - each matrix-vector product is split over the threads by column blocks, each thread
//   streaming its own share; the threads meet at a spin barrier after each product (4 per
//   layer and the head: 9 a coupling for 2 layers), not a thread-pool dispatch;
// - everything between the products (attention over <= W keys, LayerNorm, residuals,
//   ReLU, the coupling, invertible linear and ActNorm inverses) is small: every thread
//   computes it on its own copy, the same bits, so no further barrier is needed. Each
//   thread keeps its own copy of the last tau poses for the next frame's conditioning.
// The head's rows are packed in the order [mu; s], so its product is the coupling's input.
// fp32 matches the generic cached_step path to float rounding; both precisions give the
// same bits at any thread count.
#pragma once

#include "core/common/thread_pool.h"
#include "core/flow/aligned_vector.h"
#include "core/flow/flow_layers.h"
#include "core/flow/packed_gemv.h"
#include "core/flow/synthesis_options.h"
#include "core/flow/wen2021_conditioner.h"

#include <vector>

namespace fs::flow {

// One flow step as BasicFlowModel<float> holds it.
struct Wen2021StepView {
    Wen2021Conditioner<float>::View cond;
    const InvLinearWeights<float>* lin = nullptr;   // the invertible linear (its W^-1)
    const float* an_inv = nullptr;                  // 63: exp(-ActNorm logs)
    const float* an_b = nullptr;                    // 63: ActNorm bias
};

class Wen2021Synthesis {
public:
    // Whether the fast path handles these sizes: the token is [a' (kDA); cond], cond =
    // tau poses and tau + 1 controls, heads divide the token width.
    static bool supports(const Wen2021Conditioner<float>::View& v, int tau);

    // Matrix weights one step's products hold (no padding): what a frame reads per step.
    static int64_t weights_per_step(const Wen2021Conditioner<float>::View& v);

    // Lays out the weights of all steps (flow order, x -> z) in precision p (bf16 only where
    // bf16_available()). Buffers are re-used.
    void pack(const std::vector<Wen2021StepView>& steps, Precision p);
    Precision precision() const { return precision_; }
    // "gemv-fp32-<row kernel isa>" or "gemv-bf16-avx512bf16".
    std::string kernels() const;
    // Bytes of packed matrix weights one frame reads (all K steps).
    int64_t weight_bytes_per_frame() const;

    // Same contract as BasicFlowModel::synthesize with a context of tau frames: z (Tn x 63),
    // init_poses (tau x 63), controls ((tau + Tn) x 3), out ((tau + Tn) x 63; the first tau
    // rows are init_poses). Uses every thread of the pool (one if it is busy or null).
    // (Its team does not leave thread 0 alone on a busy machine, as compact's does: its
    // phases are longer, and the rule fell back on a quiet machine too.)
    SynthesisTeam run(const float* z, int Tn, int tau, const float* init_poses, const float* controls, float* out,
                      ThreadPool* pool);

    struct Layer {
        PackedGemv qkv, proj, ff1, ff2;
        const float *n1_w, *n1_b, *n2_w, *n2_b;
    };
    struct Step {
        std::vector<Layer> layers;
        PackedGemv head;   // rows [mu (kDB); s (kDB)]
        const InvLinearWeights<float>* lin;
        const float *an_inv, *an_b;
        AlignedVector<float> ring;   // per layer: K then V, W rows x d each, slot = position % W
    };
    // One thread's working rows (its own copy of everything between the products).
    struct Local {
        AlignedVector<float> pe, cond, x, o, r, h1, sc, hist;
        AlignedVector<uint32_t> xp;
        alignas(64) float h[64], tmp[64];
    };

private:
    std::vector<Step> steps_;
    std::vector<Local> locals_;
    AlignedVector<float> qkv_, r1_, f1_, r2_, mus_;   // shared product outputs
    const Wen2021Conditioner<float>* pe_ = nullptr;    // pe_row()
    int d_ = 0, cond_ = 0, H_ = 0, L_ = 0, F_ = 0, W_ = 0;
    Precision precision_ = Precision::fp32;
};

}  // namespace fs::flow
