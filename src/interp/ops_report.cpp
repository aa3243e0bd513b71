// report(key, value) and print(value) (the operation and the function): what a derivation tells its user
// besides geometry. Each lot collects its own (lots derive in parallel);
// derive() merges them in lot order, so the sums and the order of the
// prints do not depend on the threads.
//
// report: numbers, and bools as 0 or 1 (CGA's float(true)), go into the
// key's n, sum, min and max (avg = sum / n in the stats); a string value is
// counted per distinct text (CityEngine keeps string collections apart from
// numeric ones under the same key: here they are the key's `strings`). An
// array is an error at the value (the reference takes float, bool or string).
#include "interp/fns.hpp"
#include "interp/ops.hpp"

#include <cmath>

namespace proclod::interp {

using namespace ast;

bool ops::report(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const Value key = d.eval(*st.args[0], cur, f);
    const Value v = d.eval(*st.args[1], cur, f);
    if (d.aborted_) return false;
    if (v.is_array()) {
        d.shared_.diags.error(st.args[1]->loc,
                              "the value of 'report' is an array; it must be a float, bool or string");
        return false;
    }
    // New keys and string values are part of the model (its stats): they
    // count against its size limit.
    auto [it, fresh] = d.out_.reports.try_emplace(key.as_string());
    if (fresh && !d.count_model_bytes(sizeof(ReportStats) + it->first.size(), st.loc)) return false;
    ReportStats& r = it->second;
    if (v.is_string()) {
        auto [s, fresh_text] = r.strings.try_emplace(v.as_string(), 0);
        if (fresh_text && !d.count_model_bytes(sizeof(*s) + s->first.size(), st.loc)) return false;
        ++s->second;
        return false;
    }
    const double x = v.as_float();
    if (!std::isfinite(x)) {
        d.shared_.diags.error(st.args[1]->loc, "the value of 'report' is " + v.as_string() + ", not a finite number");
        return false;
    }
    r.add(x);
    return false;
}

namespace {

/// Appends `v` to the run's prints (at `at`, the print's position).
void record_print(Deriver& d, const Value& v, const SourceLoc& at, const SourceLoc& value_at) {
    std::string text = v.as_string();
    // A print is part of the model (its stats): it counts against the size limit.
    if (!d.string_fits(text.size(), value_at) || !d.count_model_bytes(sizeof(PrintRecord) + text.size(), at)) return;
    d.out_.prints.push_back(PrintRecord{at.str(), std::move(text)});
}

}  // namespace

bool ops::print(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const Value v = d.eval(*st.args[0], cur, f);
    if (d.aborted_) return false;
    record_print(d, v, st.loc, st.args[0]->loc);
    return false;
}

// The print function prints like the operation and returns its argument.
Value fns::print(Deriver& d, const Expr& call, Shape&, std::span<const Value> a) {
    if (a.empty()) return Value(0.0);
    if (!d.aborted_) record_print(d, a[0], call.loc, call.kids.empty() ? call.loc : call.kids[0]->loc);
    return a[0];
}

}  // namespace proclod::interp
