// Prints the weight tables and ASCII plots of docs/schemes.md (p = 5 uniform keyframes).
// Built as keybake-weights-table; by hand:
//   g++ -std=c++20 -I. tools/weights_table.cpp core/schemes.cpp core/timeline.cpp -o wt
//   ./wt
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/schemes.h"
#include "core/timeline.h"

namespace {

std::vector<double> weights_at(kb::Scheme scheme, const std::vector<double>& times, double t) {
    std::vector<double> w(times.size(), 0.0);
    for (const kb::KeyWeight& kw : kb::scheme_weights(scheme, times, t)) w[kw.key] = kw.weight;
    return w;
}

void print_table(kb::Scheme scheme, const std::vector<double>& times) {
    size_t p = times.size();
    double T = times.back();
    std::printf("| t/T | t (s) |");
    for (size_t k = 0; k < p; ++k) std::printf(" w%zu |", k);
    std::printf("\n|---|---|");
    for (size_t k = 0; k < p; ++k) std::printf("---|");
    std::printf("\n");
    for (int i = 0; i <= 10; ++i) {
        double t = i == 10 ? T : T * i / 10.0;
        std::vector<double> w = weights_at(scheme, times, t);
        std::printf("| %.1f | %.2f |", i / 10.0, t);
        for (double x : w) {
            if (std::fabs(x) < 0.0005) x = 0;  // no "-0.000"
            std::printf(" %.3f |", x);
        }
        std::printf("\n");
    }
}

// Weight `key` over [t_0, T]: rows are weight levels, columns times, '*' the curve,
// '|' the keyframe times.
void print_plot(kb::Scheme scheme, const std::vector<double>& times, size_t key) {
    constexpr int kColumns = 61;
    constexpr double kTop = 1.0, kBottom = -0.2, kStep = 0.1;
    int rows = int(std::lround((kTop - kBottom) / kStep)) + 1;
    std::vector<std::string> grid(size_t(rows), std::string(kColumns, ' '));
    double T = times.back();
    for (double tk : times) {
        int c = int(std::lround(tk / T * (kColumns - 1)));
        for (std::string& row : grid) row[size_t(c)] = '|';
    }
    int zero_row = int(std::lround(kTop / kStep));
    for (char& ch : grid[size_t(zero_row)])
        if (ch == ' ') ch = '-';
    for (int c = 0; c < kColumns; ++c) {
        double t = T * c / (kColumns - 1);
        double w = weights_at(scheme, times, t)[key];
        int r = int(std::lround((kTop - w) / kStep));
        if (r >= 0 && r < rows) grid[size_t(r)][size_t(c)] = '*';
    }
    std::printf("```\n");
    for (int r = 0; r < rows; ++r)
        std::printf("%5.1f %s\n", kTop - r * kStep, grid[size_t(r)].c_str());
    std::printf("      t0%*st1%*st2%*st3%*st4\n", 13, "", 13, "", 13, "", 13, "");
    std::printf("```\n");
}

}  // namespace

int main() {
    std::vector<double> times = kb::uniform_key_times(5, 0);  // 0, 0.2, ..., 0.8 s
    for (const std::string& name : kb::scheme_names()) {
        kb::Scheme scheme = *kb::parse_scheme(name);
        std::printf("### %s\n\n", name.c_str());
        print_table(scheme, times);
        std::printf("\nw1 over time:\n\n");
        print_plot(scheme, times, 1);
        std::printf("\n");
    }
}
