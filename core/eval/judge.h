// A judge: a classifier of clips by label (style or content) from their posture statistics
// (core/features/clip_statistics.h), multinomial logistic regression on standardized
// statistics (core/analysis/logistic_regression.h). Trained only on real clips: it judges
// outputs, so it must never see outputs nor the flow's latents.
#pragma once

#include "core/analysis/logistic_regression.h"
#include "core/common/error.h"

#include <string>
#include <vector>

namespace fs::eval {

struct Judge {
    std::vector<std::string> classes;   // sorted label names
    analysis::LogisticRegression model;

    std::string predict(const std::vector<float>& statistics) const;
    // P(label | statistics); 0 for a label the judge was not trained on.
    double probability(const std::vector<float>& statistics, const std::string& label) const;
};

// rows: one statistics vector (kClipStatDims) per clip; labels: one per row. Fails with
// fewer than 2 distinct labels or mismatched sizes.
Result<Judge> train_judge(const std::vector<std::vector<float>>& rows, const std::vector<std::string>& labels,
                          const analysis::LogisticRegressionOptions& options = {});

// Leave-one-out accuracy of a judge on its own real clips (each row judged by a judge
// trained on all the others): how well the statistics separate the labels at all.
Result<double> leave_one_out_accuracy(const std::vector<std::vector<float>>& rows, const std::vector<std::string>& labels,
                                      const analysis::LogisticRegressionOptions& options = {});

}  // namespace fs::eval
