#include "core/eval/style_space_scores.h"

#include "core/analysis/cluster_scores.h"
#include "core/style/style_code.h"
#include "core/style/style_metric.h"
#include "core/style/style_space.h"

#include <map>
#include <string>

namespace fs::eval {

Result<StyleSpaceScores> score_style_space(const flow::FlowModel& model, const Standardization& stats,
                                           const std::vector<EvalClip>& clips, const flow::StyleMetric& metric) {
    std::map<std::string, int> ids;
    std::vector<int> labels;
    for (const EvalClip& c : clips) {
        if (!c.label.labeled()) return file_error(c.path, "style space scores: the clip has no style label");
        labels.push_back(ids.emplace(c.label.style, static_cast<int>(ids.size())).first->second);
    }
    const int n = static_cast<int>(clips.size()), k = static_cast<int>(ids.size());
    if (k < 2 || k > n - 1)
        return make_error("style space scores: need between 2 and (clips - 1) styles, got " + std::to_string(k) +
                          " over " + std::to_string(n) + " clips");
    std::vector<float> codes, statistics;
    const size_t sd = clips[0].statistics.size();
    std::vector<style::RootMotion> roots;
    for (const EvalClip& c : clips) {
        auto code = style::embed_clip(model, stats, c.motion);
        if (!code) return file_error(c.path, code.error().message);
        codes.insert(codes.end(), code->begin(), code->end());
        roots.push_back(style::root_motion(c.motion));
        if (c.statistics.size() != sd || sd == 0) return file_error(c.path, "style space scores: malformed clip statistics");
        statistics.insert(statistics.end(), c.statistics.begin(), c.statistics.end());
    }
    StyleSpaceScores s;
    s.clips = n;
    s.styles = k;
    auto space = style::library_style_space(codes, roots);
    if (!space) return space.error();
    s.silhouette = analysis::silhouette(space->data(), n, style::kStyleCodeDim, labels);
    s.chi = analysis::calinski_harabasz(space->data(), n, style::kStyleCodeDim, labels);
    s.raw_silhouette = analysis::silhouette(codes.data(), n, style::kStyleCodeDim, labels);
    s.raw_chi = analysis::calinski_harabasz(codes.data(), n, style::kStyleCodeDim, labels);
    s.statistics_silhouette = analysis::silhouette(statistics.data(), n, static_cast<int>(sd), labels);
    s.statistics_chi = analysis::calinski_harabasz(statistics.data(), n, static_cast<int>(sd), labels);
    if (!metric.empty()) {
        auto mapped = style::apply_style_metric(metric, codes, roots);
        if (!mapped) return mapped.error();
        s.metric = true;
        s.metric_silhouette = analysis::silhouette(mapped->data(), n, metric.dims, labels);
        s.metric_chi = analysis::calinski_harabasz(mapped->data(), n, metric.dims, labels);
    }
    return s;
}

}  // namespace fs::eval
