// jobfile_toml.cpp — the TOML reader of job files (jobfile.h), on toml++.
#include "jobfile.h"

#include <toml++/toml.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace {

int fail(char *err, size_t errlen, const char *path, int line, const std::string &msg)
{
    if (line > 0) std::snprintf(err, errlen, "%s:%d: %s", path, line, msg.c_str());
    else std::snprintf(err, errlen, "%s: %s", path, msg.c_str());
    return -1;
}

} // namespace

extern "C" int wt_jf_read_toml(const char *path, wt_jf_entries *out, char *err, size_t errlen)
{
    toml::table tbl;
    try {
        tbl = toml::parse_file(path);
    } catch (const toml::parse_error &e) {
        const auto &b = e.source().begin;
        std::snprintf(err, errlen, "%s:%d:%d: not valid TOML: %.*s", path, (int)b.line, (int)b.column,
                      (int)e.description().size(), e.description().data());
        return -1;
    }
    for (auto &&[sk, sv] : tbl) {
        const int sline = (int)sv.source().begin.line;
        if (!sv.is_table())
            return fail(err, errlen, path, sline,
                        std::string(sk.str()) + ": a key outside any [section] (put it under [robot], [seam], [travel], …)");
        for (auto &&[k, v] : *sv.as_table()) {
            wt_jf_entry e;
            std::memset(&e, 0, sizeof e);
            std::snprintf(e.section, sizeof e.section, "%.*s", (int)sk.str().size(), sk.str().data());
            std::snprintf(e.key, sizeof e.key, "%.*s", (int)k.str().size(), k.str().data());
            e.line = (int)v.source().begin.line;
            if (v.is_integer() || v.is_floating_point()) {
                e.type = WT_JF_NUM;
                e.num = v.is_integer() ? (double)v.as_integer()->get() : v.as_floating_point()->get();
            } else if (v.is_string()) {
                e.type = WT_JF_STR;
                const std::string &s = v.as_string()->get();
                if (s.size() >= sizeof e.str)
                    return fail(err, errlen, path, e.line, std::string("[") + e.section + "] " + e.key + ": longer than 1023 characters");
                std::memcpy(e.str, s.c_str(), s.size() + 1);
            } else if (v.is_boolean()) {
                e.type = WT_JF_BOOL;
                e.num = v.as_boolean()->get() ? 1 : 0;
            } else if (v.is_array()) {
                e.type = WT_JF_ARR;
                const auto &a = *v.as_array();
                e.narr = 0;
                for (auto &&x : a) {
                    if (e.narr == 8) { e.narr = -1; break; }
                    if (x.is_integer()) e.arr[e.narr++] = (double)x.as_integer()->get();
                    else if (x.is_floating_point()) e.arr[e.narr++] = x.as_floating_point()->get();
                    else { e.narr = -1; break; }
                }
            } else {
                e.type = WT_JF_OTHER;
            }
            if (wt_jf_push(out, &e)) return fail(err, errlen, path, 0, "out of memory");
        }
    }
    return 0;
}
