// Rules: the public handle on a resolved program.
#include "proclod/rules.hpp"

#include "resolve/program.hpp"

#include <cassert>

namespace proclod {

Rules::Rules() = default;
Rules::~Rules() = default;
Rules::Rules(const Rules&) = default;
Rules& Rules::operator=(const Rules&) = default;

Rules Rules::load(const std::string& path, Diagnostics& diags, const RulesOptions& options) {
    Rules r;
    const int errors = diags.error_count();
    std::unique_ptr<Program> p = load_program(path, diags, options.allowed_roots, options.limits);
    r.valid_ = p != nullptr && diags.error_count() == errors;
    r.program_ = std::move(p);
    return r;
}

bool Rules::valid() const { return valid_; }

const std::string& Rules::path() const {
    static const std::string none;
    return program_ ? program_->main_path : none;
}

std::vector<std::string> Rules::rule_names() const {
    std::vector<std::string> out;
    if (!program_) return out;
    for (const RuleInfo& r : program_->rules) out.push_back(r.qname);
    return out;
}

std::string Rules::default_start_rule() const {
    if (!program_) return {};
    Diagnostics unused;  // no start rule was asked for, so nothing is reported
    const int r = program_->start_rule({}, unused);
    return r < 0 ? std::string() : program_->rules[std::size_t(r)].qname;
}

const Program& Rules::program() const {
    assert(valid_ && "Rules::program() of rules that did not load");
    static const Program empty;
    return program_ ? *program_ : empty;
}

}  // namespace proclod
