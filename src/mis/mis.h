// Chapter "MIS" (マルチプルインポータンスサンプリング): weights that combine
// several sampling techniques into one unbiased estimator (lecture 1.5).
#pragma once
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

namespace edubpt {

enum class Heuristic { Uniform, Balance, Power, Maximum };

inline const char* heuristic_name(Heuristic h) {
    switch (h) {
    case Heuristic::Uniform: return "uniform";
    case Heuristic::Balance: return "balance";
    case Heuristic::Power: return "power";
    case Heuristic::Maximum: return "maximum";
    }
    return "?";
}

// Throws std::invalid_argument naming the accepted values.
inline Heuristic parse_heuristic(const std::string& name) {
    if (name == "uniform") return Heuristic::Uniform;
    if (name == "balance") return Heuristic::Balance;
    if (name == "power") return Heuristic::Power;
    if (name == "maximum") return Heuristic::Maximum;
    throw std::invalid_argument("unknown heuristic \"" + name + "\" (expected power, balance, uniform or maximum)");
}

// ANCHOR: heuristic_weight
// Weight of technique i for a sample x, given n_k p_k(x) for every technique k
// (`weighted_pdfs`). Uniform: 1/M over the techniques that can make x
// (p_k > 0), so that condition (2) of lecture 1.5 holds; balance: n_i p_i / sum;
// power (beta = 2): (n_i p_i)^2 / sum of squares; maximum: 1 for the largest.
inline double heuristic_weight(Heuristic h, std::span<const double> weighted_pdfs, std::size_t i) {
    const double pi = weighted_pdfs[i];
    if (!(pi > 0)) return 0.0;
    double sum = 0;
    switch (h) {
    case Heuristic::Uniform:
        for (double p : weighted_pdfs) sum += p > 0 ? 1.0 : 0.0;
        return 1.0 / sum;
    case Heuristic::Balance:
        for (double p : weighted_pdfs) sum += p;
        return pi / sum;
    case Heuristic::Power:
        for (double p : weighted_pdfs) sum += p * p;
        return pi * pi / sum;
    case Heuristic::Maximum:
        for (std::size_t k = 0; k < weighted_pdfs.size(); ++k)
            if (weighted_pdfs[k] > pi || (weighted_pdfs[k] == pi && k < i)) return 0.0;  // ties: first wins
        return 1.0;
    }
    return 0.0;
}
// ANCHOR_END: heuristic_weight

// ANCHOR: heuristic_term
// The same weights from pdf ratios, as the BDPT computes them (lecture Part 6):
// with r_k = p_k / p_i, w_i = 1 / sum_k term(r_k), where term(r) is r for the
// balance heuristic, r^2 for the power heuristic and [r > 0] for uniform weights.
// The maximum heuristic is a function of the ratios too, w_i = [every r_k <= 1]
// (ties aside), but not a sum of this form, which is what the BDPT adds up.
inline double heuristic_term(Heuristic h, double ratio) {
    switch (h) {
    case Heuristic::Uniform: return ratio > 0 ? 1.0 : 0.0;
    case Heuristic::Balance: return ratio;
    case Heuristic::Power: return ratio * ratio;
    case Heuristic::Maximum: break;
    }
    throw std::invalid_argument("the maximum heuristic is not of the form 1 / sum term(r)");
}
// ANCHOR_END: heuristic_term

// The heuristics of the ratio form, which the BDPT can use, the default first:
// the viewer offers these.
inline constexpr Heuristic kBdptHeuristics[] = {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform};

}  // namespace edubpt
