// urdf.cpp — URDF serial chain → DH robot file (urdf.h, docs/robot-file.md "From URDF").
#include "urdf.h"
#include "textfile.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct V3 {
    double x = 0, y = 0, z = 0;
    V3() = default;
    V3(double a, double b, double c) : x(a), y(b), z(c) {}
    V3 operator+(const V3 &o) const { return { x + o.x, y + o.y, z + o.z }; }
    V3 operator-(const V3 &o) const { return { x - o.x, y - o.y, z - o.z }; }
    V3 operator*(double k) const { return { x * k, y * k, z * k }; }
    double dot(const V3 &o) const { return x * o.x + y * o.y + z * o.z; }
    V3 cross(const V3 &o) const { return { y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x }; }
    double norm() const { return std::sqrt(dot(*this)); }
    V3 unit() const { const double n = norm(); return { x / n, y / n, z / n }; }
};

struct M3 {
    double m[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    V3 operator*(const V3 &v) const
    {
        return { m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                 m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z };
    }
    M3 operator*(const M3 &o) const
    {
        M3 r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][0] * o.m[0][j] + m[i][1] * o.m[1][j] + m[i][2] * o.m[2][j];
        return r;
    }
    M3 T() const
    {
        M3 r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r.m[i][j] = m[j][i];
        return r;
    }
    V3 col(int c) const { return { m[0][c], m[1][c], m[2][c] }; }
    static M3 cols(const V3 &a, const V3 &b, const V3 &c)
    {
        M3 r;
        const V3 v[3] = { a, b, c };
        for (int j = 0; j < 3; ++j) { r.m[0][j] = v[j].x; r.m[1][j] = v[j].y; r.m[2][j] = v[j].z; }
        return r;
    }
};

struct Tf {
    M3 R;
    V3 p;
    Tf operator*(const Tf &o) const { return { R * o.R, R * o.p + p }; }
    Tf inv() const { const M3 Rt = R.T(); return { Rt, (Rt * p) * -1.0 }; }
};

Tf from_pose(const urdf::Pose &ps)
{
    Tf t;
    const double x = ps.rotation.x, y = ps.rotation.y, z = ps.rotation.z, w = ps.rotation.w;
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    const double a = x / n, b = y / n, c = z / n, d = w / n;
    t.R.m[0][0] = 1 - 2 * (b * b + c * c); t.R.m[0][1] = 2 * (a * b - c * d); t.R.m[0][2] = 2 * (a * c + b * d);
    t.R.m[1][0] = 2 * (a * b + c * d); t.R.m[1][1] = 1 - 2 * (a * a + c * c); t.R.m[1][2] = 2 * (b * c - a * d);
    t.R.m[2][0] = 2 * (a * c - b * d); t.R.m[2][1] = 2 * (b * c + a * d); t.R.m[2][2] = 1 - 2 * (a * a + b * b);
    t.p = { ps.position.x, ps.position.y, ps.position.z };
    return t;
}

Tf from_xyz_rotvec(const double v[6])
{
    Tf t;
    t.p = { v[0], v[1], v[2] };
    const V3 r(v[3], v[4], v[5]);
    const double th = r.norm();
    if (th > 0) {
        const V3 k = r * (1 / th);
        const double c = std::cos(th), s = std::sin(th), C = 1 - c;
        t.R.m[0][0] = c + k.x * k.x * C; t.R.m[0][1] = k.x * k.y * C - k.z * s; t.R.m[0][2] = k.x * k.z * C + k.y * s;
        t.R.m[1][0] = k.y * k.x * C + k.z * s; t.R.m[1][1] = c + k.y * k.y * C; t.R.m[1][2] = k.y * k.z * C - k.x * s;
        t.R.m[2][0] = k.z * k.x * C - k.y * s; t.R.m[2][1] = k.z * k.y * C + k.x * s; t.R.m[2][2] = c + k.z * k.z * C;
    }
    return t;
}

/* rotation vector of R (log map), stable near π */
V3 rotvec(const M3 &R)
{
    const double tr = R.m[0][0] + R.m[1][1] + R.m[2][2];
    const double c = std::fmax(-1.0, std::fmin(1.0, (tr - 1) / 2));
    const double th = std::acos(c);
    if (th < 1e-12) return { 0, 0, 0 };
    if (th > M_PI - 1e-6) {
        // axis from the symmetric part: R = 2kkᵀ − I
        int i = 0;
        for (int k = 1; k < 3; ++k)
            if (R.m[k][k] > R.m[i][i]) i = k;
        double k3[3];
        k3[i] = std::sqrt(std::fmax(0.0, (R.m[i][i] + 1) / 2));
        for (int j = 0; j < 3; ++j)
            if (j != i) k3[j] = (R.m[i][j] + R.m[j][i]) / (4 * k3[i]);
        return V3(k3[0], k3[1], k3[2]).unit() * th;
    }
    const double s = 2 * std::sin(th);
    return V3(R.m[2][1] - R.m[1][2], R.m[0][2] - R.m[2][0], R.m[1][0] - R.m[0][1]) * (th / s);
}

struct Capture : public console_bridge::OutputHandler {
    std::string last;
    void log(const std::string &text, console_bridge::LogLevel level, const char *, int) override
    {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && last.empty()) last = text;
    }
};

int fail(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

struct Body { // a mass in the base frame at q = 0
    double m;
    V3 c;
    M3 I; // about c, base axes
};

/* every inertial rigidly attached to `link` (through fixed joints), in the
 * base frame at q = 0 (T = base ← link); moving joints met are recorded */
void collect(const urdf::LinkConstSharedPtr &link, const Tf &T, const std::string &chain_child,
             std::vector<Body> &out, std::vector<std::string> &skipped)
{
    if (link->inertial && link->inertial->mass > 0) {
        const auto &in = *link->inertial;
        const Tf Tc = T * from_pose(in.origin);
        M3 Ic;
        Ic.m[0][0] = in.ixx; Ic.m[1][1] = in.iyy; Ic.m[2][2] = in.izz;
        Ic.m[0][1] = Ic.m[1][0] = in.ixy;
        Ic.m[0][2] = Ic.m[2][0] = in.ixz;
        Ic.m[1][2] = Ic.m[2][1] = in.iyz;
        out.push_back({ in.mass, Tc.p, Tc.R * Ic * Tc.R.T() });
    }
    for (const auto &j : link->child_joints) {
        if (j->child_link_name == chain_child) continue;
        auto child = link->child_links.end();
        urdf::LinkConstSharedPtr cl;
        for (const auto &l : link->child_links)
            if (l->name == j->child_link_name) cl = l;
        (void)child;
        if (!cl) continue;
        /* a moving joint off the chain (a gripper finger, …) is frozen at q = 0 */
        if (j->type != urdf::Joint::FIXED) skipped.push_back(j->name);
        collect(cl, T * from_pose(j->parent_to_joint_origin_transform), "", out, skipped);
    }
}

std::string num(double v)
{
    char b[40];
    if (std::fabs(v) < 1e-15) v = 0;
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

} // namespace

extern "C" int wt_urdf_to_robotfile(const char *path, const char *base, const char *tip, const double *tool,
                                    char **text, char *err, size_t errlen)
{
    *text = nullptr;
    char *buf = nullptr; /* the one reader of user-named files: regular files only (a FIFO cannot hang) */
    if (wt_read_text_file(path, 16u << 20, &buf, nullptr, err, errlen)) return -1;
    const std::string xml(buf);
    std::free(buf);
    Capture cap;
    console_bridge::useOutputHandler(&cap);
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!model) return fail(err, errlen, "%s: not a valid URDF: %s", path, cap.last.empty() ? "parse error" : cap.last.c_str());
    auto lb = model->getLink(base), lt = model->getLink(tip);
    std::string names;
    {
        std::vector<urdf::LinkSharedPtr> links;
        model->getLinks(links);
        for (size_t i = 0; i < links.size() && i < 24; ++i) names += (i ? " " : "") + links[i]->name;
    }
    if (!lb) return fail(err, errlen, "%s: --base %s: no such link (links: %s)", path, base, names.c_str());
    if (!lt) return fail(err, errlen, "%s: --tip %s: no such link (links: %s)", path, tip, names.c_str());
    // the chain: from tip up to base
    std::vector<urdf::JointConstSharedPtr> chain;
    for (auto l = lt; l && l->name != base; l = l->getParent()) {
        if (!l->parent_joint) return fail(err, errlen, "%s: link %s is not below link %s (no chain from --base to --tip)", path, tip, base);
        chain.insert(chain.begin(), l->parent_joint);
    }
    if (lt->name == lb->name) return fail(err, errlen, "%s: --base and --tip are the same link", path);
    // frames at q = 0 along the chain
    Tf T; // base ← current link
    struct J { urdf::JointConstSharedPtr j; Tf Tj; V3 P, Z; Tf Tchild; };
    std::vector<J> mov;
    std::vector<Tf> link_tf; // base ← child link of each chain joint
    for (const auto &j : chain) {
        const Tf Tj = T * from_pose(j->parent_to_joint_origin_transform);
        switch (j->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
            if (j->mimic) return fail(err, errlen, "%s: joint %s mimics %s: a serial robot file has independent joints", path, j->name.c_str(), j->mimic->joint_name.c_str());
            const V3 ax(j->axis.x, j->axis.y, j->axis.z);
            if (!(ax.norm() > 1e-9)) return fail(err, errlen, "%s: joint %s has a zero axis", path, j->name.c_str());
            mov.push_back({ j, Tj, Tj.p, (Tj.R * ax).unit(), Tj });
            break;
        }
        case urdf::Joint::FIXED: break;
        default:
            return fail(err, errlen, "%s: joint %s is %s: only revolute, continuous, prismatic and fixed joints make a serial robot", path, j->name.c_str(),
                        j->type == urdf::Joint::FLOATING ? "floating" : j->type == urdf::Joint::PLANAR ? "planar" : "of unknown type");
        }
        T = Tj; // the child link's frame is the joint frame (URDF)
        link_tf.push_back(T);
    }
    const int n = (int)mov.size();
    if (n == 0) return fail(err, errlen, "%s: no moving joint between %s and %s", path, base, tip);
    if (n > 6) return fail(err, errlen, "%s: %d moving joints between %s and %s: at most 6", path, n, base, tip);
    const Tf T_tip = T;
    // DH frames o_i, x_i, z_i (i = 0 … n)
    std::vector<V3> o(n + 1), x(n + 1), z(n + 1);
    const double eps = 1e-9;
    z[0] = mov[0].Z;
    o[0] = mov[0].P + mov[0].Z * (V3(0, 0, 0) - mov[0].P).dot(mov[0].Z); // base origin projected onto A_1
    for (int i = 1; i < n; ++i) {
        const V3 P1 = mov[i - 1].P, Z1 = mov[i - 1].Z, P2 = mov[i].P, Z2 = mov[i].Z;
        z[i] = Z2;
        const V3 c = Z1.cross(Z2);
        const V3 xprev = i > 1 ? x[i - 1] : V3();
        if (c.norm() > 1e-9) {
            // closest points P1 + t Z1, P2 + u Z2
            const V3 w = P1 - P2;
            const double b = Z1.dot(Z2), d = Z1.dot(w), e = Z2.dot(w), den = 1 - b * b;
            const double t = (b * e - d) / den, u = (e - b * d) / den;
            const V3 F1 = P1 + Z1 * t, F2 = P2 + Z2 * u;
            o[i] = F2;
            if ((F2 - F1).norm() > eps) x[i] = (F2 - F1).unit();
            else {
                x[i] = c.unit();
                if (i > 1 && x[i].dot(xprev) < 0) x[i] = x[i] * -1.0;
            }
        } else {
            // parallel: the common normal through o_{i−1}
            const V3 F2 = P2 + Z2 * (o[i - 1] - P2).dot(Z2);
            o[i] = F2;
            if ((F2 - o[i - 1]).norm() > eps) x[i] = (F2 - o[i - 1]).unit();
            else x[i] = V3(); // coincident: fixed below
        }
    }
    // frame n: ∥ A_n through the tip origin's projection; x_n = x_{n−1}
    z[n] = mov[n - 1].Z;
    o[n] = mov[n - 1].P + mov[n - 1].Z * (T_tip.p - mov[n - 1].P).dot(mov[n - 1].Z);
    // undefined x (coincident axes, n = 1): the base x, else the previous
    auto perp = [](const V3 &v, const V3 &zz) { const V3 r = v - zz * v.dot(zz); return r.norm() > 1e-6 ? r.unit() : V3(); };
    for (int i = 1; i < n; ++i)
        if (x[i].norm() < 0.5) {
            x[i] = i > 1 ? perp(x[i - 1], z[i]) : V3();
            if (x[i].norm() < 0.5) x[i] = perp(V3(1, 0, 0), z[i]);
            if (x[i].norm() < 0.5) x[i] = perp(V3(0, 1, 0), z[i]);
        }
    x[n] = n > 1 ? x[n - 1] : perp(T_tip.R.col(0), z[n]);
    if (x[n].norm() < 0.5) x[n] = perp(V3(1, 0, 0), z[n]);
    if (x[n].norm() < 0.5) x[n] = perp(V3(0, 1, 0), z[n]);
    x[0] = n > 1 ? perp(x[1], z[0]) : x[n];
    if (x[0].norm() < 0.5) x[0] = perp(V3(1, 0, 0), z[0]);
    if (x[0].norm() < 0.5) x[0] = perp(V3(0, 1, 0), z[0]);
    std::vector<Tf> F(n + 1);
    for (int i = 0; i <= n; ++i) F[i] = { M3::cols(x[i], z[i].cross(x[i]), z[i]), o[i] };
    // DH parameters
    struct DH { double a, alpha, d, theta; };
    std::vector<DH> dh(n);
    for (int i = 1; i <= n; ++i) {
        const V3 dz = o[i] - o[i - 1];
        DH &p = dh[i - 1];
        p.d = dz.dot(z[i - 1]);
        p.a = dz.dot(x[i]);
        p.theta = std::atan2(x[i - 1].cross(x[i]).dot(z[i - 1]), x[i - 1].dot(x[i]));
        p.alpha = std::atan2(z[i - 1].cross(z[i]).dot(x[i]), z[i - 1].dot(z[i]));
        const V3 resid = dz - z[i - 1] * p.d - x[i] * p.a;
        if (resid.norm() > 1e-7 * (1 + dz.norm()) || std::fabs(x[i].dot(z[i - 1])) > 1e-7)
            return fail(err, errlen, "%s: internal: DH frame %d is not on the common normal (%.3g m)", path, i, resid.norm());
    }
    // inertials into the DH frames
    std::vector<std::string> skipped;
    struct L { double m; V3 c; M3 I; };
    std::vector<L> lump(n);
    size_t ci = 0;
    for (int i = 0; i < n; ++i) {
        // chain joints from moving joint i up to (not including) moving joint i+1
        std::vector<Body> bodies;
        while (ci < chain.size() && chain[ci] != mov[i].j) ++ci;
        for (size_t k = ci; k < chain.size(); ++k) {
            if (k > ci && chain[k]->type != urdf::Joint::FIXED) break;
            const auto child = model->getLink(chain[k]->child_link_name);
            const std::string next_child = k + 1 < chain.size() ? chain[k + 1]->child_link_name : "";
            // the chain link itself and its fixed side branches; the next chain link is visited by the loop
            std::vector<Body> b;
            urdf::LinkConstSharedPtr cl = child;
            collect(cl, link_tf[k], next_child, b, skipped);
            bodies.insert(bodies.end(), b.begin(), b.end());
        }
        double m = 0;
        V3 c;
        for (const auto &b : bodies) { m += b.m; c = c + b.c * b.m; }
        L &l = lump[i];
        l.m = m;
        if (m > 0) {
            c = c * (1 / m);
            M3 I;
            for (int r = 0; r < 3; ++r)
                for (int s = 0; s < 3; ++s) I.m[r][s] = 0;
            for (const auto &b : bodies) {
                const V3 d = b.c - c;
                for (int r = 0; r < 3; ++r)
                    for (int s = 0; s < 3; ++s) {
                        const double dr = r == 0 ? d.x : r == 1 ? d.y : d.z, ds = s == 0 ? d.x : s == 1 ? d.y : d.z;
                        I.m[r][s] += b.I.m[r][s] + b.m * ((r == s ? d.dot(d) : 0) - dr * ds);
                    }
            }
            // into DH frame i (q = 0: frame i and the link move together)
            const Tf Fi = F[i + 1];
            l.c = Fi.inv().R * (c - Fi.p);
            l.I = Fi.R.T() * I * Fi.R;
        }
    }
    // the text
    std::ostringstream out;
    std::string rname = model->getName();
    for (auto &ch : rname)
        if (!(std::isalnum((unsigned char)ch) || ch == '_' || ch == '-')) ch = '_';
    if (rname.empty()) rname = "urdf_robot";
    if (rname.size() > 31) rname.resize(31);
    out << "# " << rname << " — converted by `weldtrack robot --from-urdf " << path << " --base " << base << " --tip " << tip
        << "`\n# DH frames from the joint axes' common normals (docs/robot-file.md, \"From URDF\"); q is each URDF joint's value.\n"
        << "# Inertials of the links rigidly attached to each moving link, lumped into its DH frame.\n";
    if (!skipped.empty()) {
        out << "# frozen at q = 0, their links lumped into the link they hang from (moving joints off the chain):";
        for (const auto &s : skipped) out << " " << s;
        out << "\n";
    }
    out << "robot " << rname << "\n";
    out << "gravity 0 0 -9.81\n";
    out << "task " << (n == 6 ? "pose" : "x y z") << "\n";
    const V3 rb = rotvec(F[0].R);
    out << "base " << num(F[0].p.x) << " " << num(F[0].p.y) << " " << num(F[0].p.z) << "  " << num(rb.x) << " " << num(rb.y) << " "
        << num(rb.z) << "   # " << base << " <- DH frame 0\n";
    Tf Tt = F[n].inv() * T_tip;
    if (tool) Tt = Tt * from_xyz_rotvec(tool);
    const V3 rt = rotvec(Tt.R);
    out << "tool " << num(Tt.p.x) << " " << num(Tt.p.y) << " " << num(Tt.p.z) << "  " << num(rt.x) << " " << num(rt.y) << " " << num(rt.z)
        << "   # DH frame " << n << " <- " << tip << (tool ? " <- --tool" : "") << "\n";
    out << "# torch_mass 0   # kg: the welding torch on the flange (torch_com, torch_inertia: docs/robot-file.md)\n";
    for (int i = 0; i < n; ++i) {
        const auto &j = mov[i].j;
        const bool prism = j->type == urdf::Joint::PRISMATIC;
        std::string jn = j->name;
        for (auto &ch : jn)
            if (std::isspace((unsigned char)ch) || ch == '#') ch = '_';
        if (jn.size() > 31) jn.resize(31);
        out << "\njoint " << (prism ? "prismatic " : "revolute ") << jn << "\n";
        out << "  dh " << num(dh[i].a) << " " << num(dh[i].alpha) << " " << num(dh[i].d) << " " << num(dh[i].theta) << "\n";
        double lo = -2 * M_PI, hi = 2 * M_PI, vel = 0, eff = 0;
        const bool cont = j->type == urdf::Joint::CONTINUOUS;
        if (j->limits) {
            if (!cont) { lo = j->limits->lower; hi = j->limits->upper; }
            vel = j->limits->velocity;
            eff = j->limits->effort;
        } else if (!cont) {
            return fail(err, errlen, "%s: joint %s has no <limit>: revolute and prismatic joints need lower/upper", path, j->name.c_str());
        }
        if (!(lo < hi)) return fail(err, errlen, "%s: joint %s: limit lower %g is not below upper %g", path, j->name.c_str(), lo, hi);
        out << "  limits " << num(lo) << " " << num(hi) << (cont ? "   # continuous in the URDF: ±2π here" : "") << "\n";
        if (vel > 0) out << "  vel_max " << num(vel) << "\n";
        else out << "  # vel_max: none in the URDF (default " << (prism ? "0.25 m/s" : "1 rad/s") << ")\n";
        if (!(lo <= 0 && 0 <= hi)) out << "  home " << num(0.5 * (lo + hi)) << "\n";
        const L &l = lump[i];
        if (l.m > 0) {
            out << "  mass " << num(l.m) << "\n";
            out << "  com " << num(l.c.x) << " " << num(l.c.y) << " " << num(l.c.z) << "\n";
            out << "  inertia " << num(l.I.m[0][0]) << " " << num(l.I.m[1][1]) << " " << num(l.I.m[2][2]) << " " << num(l.I.m[0][1]) << " "
                << num(l.I.m[0][2]) << " " << num(l.I.m[1][2]) << "\n";
        } else {
            out << "  # no inertial in the URDF for this link\n";
        }
        out << "  # effort limit " << num(eff) << (prism ? " N" : " N·m") << " in the URDF; fill in the drive:\n";
        out << "  # motor 0.35 0.0006 0.125 0.125 101   # R_ohm L_H kM_Nm_per_A kw_V_s_per_rad gear\n";
        out << "  # friction " << (j->dynamics ? num(j->dynamics->damping) + " " + num(j->dynamics->friction) : std::string("0 0"))
            << "   # viscous, Coulomb at the joint" << (j->dynamics ? " (the URDF's <dynamics>)" : "") << "\n";
        out << "  # rotor_inertia 3e-5\n  # supply 48\n  # encoder 4096\n";
    }
    const std::string s = out.str();
    *text = static_cast<char *>(std::malloc(s.size() + 1));
    if (!*text) return fail(err, errlen, "out of memory");
    std::memcpy(*text, s.c_str(), s.size() + 1);
    return 0;
}
