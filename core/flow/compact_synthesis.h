// CompactSynthesis: batch-1 autoregressive synthesis (the flow's inverse, frame after
// frame) for the `compact` conditioner, split over the cores inside each frame.
//
// One frame inverts K couplings in sequence, and each coupling runs a Transformer over
// tau + 1 tokens (tau = the model's context, 10 by default): tau context tokens (the
// previous frames) and the query token [a'; c_t]. The work splits in two:
// - the context tokens' embeddings and their first-layer LayerNorm and Q, K, V depend
//   only on the previous frames, not on a'. Each frame's context embedding W_ctx [x; c]
//   is kept in a ring, so only the newest frame is embedded, at the start of the frame,
//   couplings divided over the threads. Alone, a thread makes all tau tokens there; with
//   helpers, only the newest frame's token, because tokens 0 .. tau - 2 (older frames)
//   were made during the previous frame, by the helpers while thread 0 finished each
//   coupling (below), into the second of two buffers;
// - the rest follows a' from coupling to coupling. Every operation except attention is
//   row-wise, so the tau + 1 token rows are divided over the threads, which meet at a spin
//   barrier once per layer (after each has written its rows' keys and values). The last
//   layer is needed only for the query token; thread 0 finishes it, inverts the coupling,
//   the invertible linear and ActNorm, and the next coupling starts.
// Matrix products use PackedLinear: pack() lays the weights out (~1 ms for the shipped
// model), and BasicFlowModel packs again after parameters_changed(), as it rebuilds its
// other derived weights. The numbers match the generic inverse to float rounding and do
// not depend on the thread count.
#pragma once

#include "core/common/thread_pool.h"
#include "core/flow/aligned_vector.h"
#include "core/flow/compact_conditioner.h"
#include "core/flow/packed_linear.h"
#include "core/flow/synthesis_options.h"

#include <vector>

namespace fs::flow {

// One flow step as BasicFlowModel<float> holds it.
struct CompactStepView {
    CompactConditioner<float>::View cond;
    const float* winv = nullptr;     // 63 x 63, inverse of the invertible linear (x = h Winv^T)
    const float* an_inv = nullptr;   // 63: exp(-ActNorm logs)
    const float* an_b = nullptr;     // 63: ActNorm bias
};

class CompactSynthesis {
public:
    // Whether the fast path handles this conditioner's sizes (d_model and d_ff multiples
    // of 32, heads dividing d_model); otherwise use the generic inverse.
    static bool supports(const CompactConditioner<float>::View& v);

    // Lays out the weights of all steps (flow order, x -> z). Buffers are re-used.
    void pack(const std::vector<CompactStepView>& steps);

    // Same contract as BasicFlowModel::synthesize: z (Tn x 63), init_poses (tau x 63),
    // controls ((tau + Tn) x 3), out ((tau + Tn) x 63; the first tau rows are init_poses).
    // Uses up to 4 threads of the pool (fewer if the pool is busy or smaller); on a busy
    // machine thread 0 goes on alone (SynthesisTeam says from which frame).
    SynthesisTeam run(const float* z, int Tn, const float* init_poses, const float* controls, float* out,
                      ThreadPool* pool);

    struct Layer {
        PackedLinear qkv, q, kv, proj, ff1, ff2;   // q and kv: the last layer's split
        const float *ln1_w, *ln1_b, *ln2_w, *ln2_b;
    };
    struct Step {
        PackedLinear ctx_in, q_in, head, winv;
        std::vector<Layer> layers;
        const float *pos, *lnf_w, *lnf_b, *an_inv, *an_b;
        // Per frame, two frames apart (this frame's, the next one's): context tokens (tau x d)
        // and their layer-0 Q|K|V (tau x 3d).
        AlignedVector<float> E[2], qkvc[2];
        AlignedVector<float> ring;      // W_ctx [x; c] + b of the last tau frames, slot = frame % tau
    };

private:
    std::vector<Step> steps_;
    int tau_ = 0, d_ = 0, H_ = 0, L_ = 0, F_ = 0;   // context, d_model, heads, layers, d_ff
};

}  // namespace fs::flow
