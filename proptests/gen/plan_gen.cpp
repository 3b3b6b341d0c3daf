#include "gen/plan_gen.h"

#include <algorithm>
#include <random>
#include <set>
#include <sstream>

namespace instinct::prop {

namespace {

// Uniform in [lo, hi] regardless of size; shrinks towards `target`.
template <class T>
rc::Gen<T> uniformT(int64_t lo, int64_t hi, int64_t target) {
  return rc::Gen<T>([lo, hi, target](const rc::Random& random, int) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
    const int64_t v = lo + static_cast<int64_t>(rc::Random(random).next() % span);
    return rc::shrinkable::shrinkRecur(static_cast<T>(v),
                                       [target](T x) { return rc::shrink::towards<T>(x, static_cast<T>(target)); });
  });
}

rc::Gen<uint32_t> u(uint32_t lo, uint32_t hi) { return uniformT<uint32_t>(lo, hi, lo); }
rc::Gen<int32_t> s(int32_t lo, int32_t hi) {
  return uniformT<int32_t>(lo, hi, std::min<int64_t>(std::max<int64_t>(0, lo), hi));
}
template <class T>
rc::Gen<T> just(T v) {
  return rc::gen::just(v);
}

// Upper bound of a count that grows with size: lo at size 0, hi from size 100.
int bound(int lo, int hi, int size) {
  const int s = std::min(std::max(size, 0), 100);
  return std::min(hi, lo + ((hi - lo) * s + 99) / 100);
}

rc::Gen<uint32_t> idValue(uint32_t max) {
  return choose<uint32_t>({{6, u(1, 4)}, {1, just<uint32_t>(0)}, {1, just(max)}, {1, u(0, max)}});
}

rc::Gen<uint32_t> priorityGen(uint32_t max) {
  return choose<uint32_t>({{8, u(1, 3)}, {1, just<uint32_t>(0)}, {1, just(max)}, {1, just(max - 1)}, {1, u(0, max)}});
}

rc::Gen<uint32_t> retryGen(uint32_t max) {
  return choose<uint32_t>({{4, just<uint32_t>(0)}, {3, u(1, 3)}, {1, just(max)}, {1, u(0, max)}});
}

rc::Gen<uint32_t> orderGen(uint32_t max) {
  return choose<uint32_t>({{6, u(0, 3)}, {1, just(max)}, {1, u(0, max)}});
}

rc::Gen<int32_t> valueGen() {
  return choose<int32_t>({{6, s(-3, 3)}, {1, just<int32_t>(-32768)}, {1, just<int32_t>(32767)},
                          {2, s(-32768, 32767)}});
}

rc::Gen<int32_t> hysteresisGen(bool drive, uint32_t max) {
  if (drive)
    return choose<int32_t>({{3, just<int32_t>(0)}, {4, s(0, 4)}, {1, s(-3, -1)}, {1, just<int32_t>(32767)},
                            {1, just<int32_t>(-32768)}, {1, s(-32768, 32767)}});
  return choose<int32_t>({{3, just<int32_t>(0)}, {4, s(0, 4)}, {1, just(static_cast<int32_t>(max))},
                          {1, s(0, static_cast<int32_t>(max))}});
}

// CEs release more often (TR) than drives, so competences get to climb.
rc::Gen<uint32_t> comparatorGen(bool drive) {
  return choose<uint32_t>({{drive ? 3u : 6u, just<uint32_t>(4)},   // TR: always releases
                           {4, just<uint32_t>(2)},   // GT
                           {4, just<uint32_t>(3)},   // LT
                           {2, just<uint32_t>(0)},   // EQ
                           {1, just<uint32_t>(1)},   // NE
                           {1, just<uint32_t>(5)},   // FL
                           {1, u(6, 255)}});         // bad code
}

rc::Gen<ReleaserSpec> releaserGen(bool drive, uint32_t max) {
  return rc::gen::exec([drive, max] {
    ReleaserSpec r;
    r.comparator = *comparatorGen(drive);
    r.sense = *u(0, 2);
    r.value = *valueGen();
    r.hysteresis = *hysteresisGen(drive, max);
    r.flexHysteresis = *hysteresisGen(drive, max);
    return r;
  });
}

rc::Gen<ChildRef> childGen() {
  return rc::gen::exec([] {
    ChildRef c;
    c.near = *chooseIndex({1, 2}) == 1;
    c.pick = *u(0, 15);
    return c;
  });
}

// A list of 0 (or 1) to `hi` elements; shrinking may drop any of them.
template <class T>
rc::Gen<std::vector<T>> list(bool nonEmpty, int hi, rc::Gen<T> g) {
  auto c = rc::gen::container<std::vector<T>>(std::move(g));
  return rc::gen::resize(hi, nonEmpty ? rc::gen::nonEmpty(c) : c);
}

rc::Gen<NodeSpec> nodeGen(uint32_t max, int size) {
  return rc::gen::exec([max, size] {
    NodeSpec n;
    n.level = static_cast<int>(*u(1, static_cast<uint32_t>(bound(1, 4, size))));
    n.competence = *chooseIndex({1, 1}) == 0;
    const int children = bound(1, 5, size);
    if (n.competence) {
      n.useOR = *chooseIndex({1, 1}) == 1;
      // A third of the competences climb: every CE below the highest
      // priority releases (TR) and the highest group reads a sense, so the
      // competence enters low and works up towards the goal as senses change.
      const bool climbing = *chooseIndex({2, 1}) == 1;
      n.ces = *list(true, children, rc::gen::exec([max] {
        CESpec ce;
        ce.child = *childGen();
        ce.priority = *priorityGen(max);
        ce.retryLimit = *retryGen(max);
        ce.releaser = *releaserGen(false, max);
        return ce;
      }));
      if (climbing) {
        uint32_t top = 0;
        for (const CESpec& ce : n.ces) top = std::max(top, ce.priority);
        for (CESpec& ce : n.ces) {
          if (ce.priority < top) ce.releaser.comparator = 4;
          else if (ce.releaser.comparator == 4) ce.releaser.comparator = 2;
        }
      }
    } else {
      n.apes = *list(true, children, rc::gen::exec([max] {
        APESpec ape;
        ape.child = *childGen();
        ape.order = *orderGen(max);
        return ape;
      }));
    }
    return n;
  });
}

rc::Gen<DriveSpec> driveGen(uint32_t max) {
  return rc::gen::exec([max] {
    DriveSpec d;
    d.child = *childGen();
    d.priority = *priorityGen(max);
    d.interval = *choose<uint32_t>({{5, just<uint32_t>(0)}, {3, u(1, 4)}, {1, just<uint32_t>(65535)}, {1, u(0, 65535)}});
    d.releaser = *releaserGen(true, max);
    d.rampInterval = *choose<uint32_t>({{4, just<uint32_t>(0)}, {3, u(1, 3)}, {1, just(max)}});
    d.rampIncrement = *choose<uint32_t>({{4, u(0, 3)}, {1, just(max)}, {1, u(0, max)}});
    d.urgencyMultiplier = *choose<uint32_t>({{3, just<uint32_t>(0)}, {3, u(1, 64)}, {1, just(max)}, {1, u(0, max)}});
    return d;
  });
}

}  // namespace

rc::Gen<uint32_t> chooseIndex(std::vector<uint32_t> weights) {
  uint64_t total = 0;
  for (uint32_t w : weights) total += w;
  return rc::Gen<uint32_t>([weights, total](const rc::Random& random, int) {
    uint64_t x = rc::Random(random).next() % total;
    uint32_t i = 0;
    while (x >= weights[i]) x -= weights[i++];
    return rc::shrinkable::shrinkRecur(i, [](uint32_t v) { return rc::shrink::towards<uint32_t>(v, 0); });
  });
}

rc::Gen<int32_t> uniform(int32_t lo, int32_t hi) { return s(lo, hi); }
rc::Gen<uint32_t> index(uint32_t n) { return u(0, n - 1); }

rc::Gen<PlanSpec> genPlan(int bits) {
  return rc::gen::withSize([bits](int size) {
    return rc::gen::exec([bits, size] {
      PlanSpec p;
      p.bits = bits;
      const uint32_t max = p.maxId();
      p.idMode = static_cast<int>(*chooseIndex({6, 2, 2}));
      p.idSeed = *u(0, 1u << 30);  // picked in every mode, so shrinking the mode keeps the other picks
      p.keepUnreachable = *chooseIndex({3, 1}) == 1;
      p.childrenFirst = *chooseIndex({1, 1}) == 1;
      p.senses = *list(true, bound(1, 3, size), idValue(max));
      p.actionIds = *list(true, bound(1, 3, size), idValue(max));
      p.actions = *list(true, bound(1, 4, size), rc::gen::exec([] {
        ActionSpec a;
        a.actionId = *u(0, 2);
        a.value = *choose<int32_t>(
            {{6, s(-2, 2)}, {1, just<int32_t>(-32768)}, {1, just<int32_t>(32767)}, {1, s(-32768, 32767)}});
        return a;
      }));
      p.nodes = *list(false, bound(0, 8, size), nodeGen(max, size));
      p.drives = *list(true, bound(1, 4, size), driveGen(max));
      p.planPrefix = *chooseIndex({3, 1}) == 1;
      p.slack = *choose<uint32_t>({{3, just<uint32_t>(0)}, {1, u(1, 3)}});
      p.monitor = *list(false, bound(0, 4, size), rc::gen::exec([] {
        PlanSpec::MonitorSpec m;
        m.pick = *u(0, 63);
        m.flags = *u(0, 63);
        return m;
      }));
      return p;
    });
  });
}

rc::Gen<PlanSpec> genInterruptionPlan(int bits) {
  return rc::gen::exec([bits] {
    PlanSpec p;
    p.bits = bits;
    p.senses = {1, 2, 3};
    p.actionIds = {1, 2};
    p.actions = {ActionSpec{0, 0}, ActionSpec{1, 0}};
    // GT or LT around a small threshold, latched bands of 0..4 with the
    // flexible one drawn apart from the plain one.
    auto band = [](uint32_t sense) {
      ReleaserSpec r;
      r.sense = sense;
      r.comparator = *chooseIndex({1, 1}) == 0 ? 2u : 3u;
      r.value = *s(-2, 2);
      r.hysteresis = *s(0, 4);
      r.flexHysteresis = *s(0, 4);
      return r;
    };
    NodeSpec c;
    c.competence = true;
    c.level = 1;
    CESpec ce;
    ce.child = ChildRef{false, 1};  // action 2
    ce.priority = 1;
    ce.releaser = band(2);          // sense 3
    c.ces = {ce};
    p.nodes = {c};
    DriveSpec high;  // sense 1 == 1 interrupts
    high.child = ChildRef{false, 0};  // action 1
    high.priority = 3;
    high.releaser.sense = 0;
    high.releaser.comparator = 0;
    high.releaser.value = 1;
    DriveSpec low;
    low.child = ChildRef{true, 0};  // the competence
    low.priority = 2;
    low.releaser = band(1);  // sense 2
    p.drives = {high, low};
    return p;
  });
}

uint32_t PlanSpec::resolve(const ChildRef& c, int level) const {
  const uint32_t nA = static_cast<uint32_t>(actions.size());
  std::vector<uint32_t> lower, near;
  for (uint32_t i = 0; i < nA; ++i) lower.push_back(i);
  int top = 0;
  for (const NodeSpec& n : nodes) top = std::max(top, n.level);
  const int nearLevel = level > 4 ? top : level - 1;
  for (uint32_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].level >= level) continue;
    lower.push_back(nA + i);
    if (nodes[i].level == nearLevel) near.push_back(nA + i);
  }
  if (c.near && !near.empty()) return near[c.pick % near.size()];
  return lower[c.pick % lower.size()];
}

int PlanSpec::depthOf(uint32_t n) const {
  if (n < actions.size()) return 0;
  const NodeSpec& node = nodes[n - actions.size()];
  int d = 0;
  for (const CESpec& ce : node.ces) d = std::max(d, depthOf(resolve(ce.child, node.level)));
  for (const APESpec& a : node.apes) d = std::max(d, depthOf(resolve(a.child, node.level)));
  return d + 1;
}

// ---------------------------------------------------------------------------

namespace {

struct Layout {
  std::vector<bool> keepNode;  // by node number (actions first)
  // IDs by node number, by (node, child index) for CEs/APEs, by drive.
  std::vector<uint32_t> nodeId;
  std::vector<std::vector<uint32_t>> childId;
  std::vector<uint32_t> driveId;
  size_t count = 0;
};

Layout layout(const PlanSpec& p) {
  Layout l;
  const size_t nA = p.actions.size(), nN = p.nodes.size();
  l.keepNode.assign(nA + nN, p.keepUnreachable);
  if (!p.keepUnreachable) {
    std::vector<uint32_t> todo;
    for (const DriveSpec& d : p.drives) todo.push_back(p.resolve(d.child, 5));
    while (!todo.empty()) {
      const uint32_t n = todo.back();
      todo.pop_back();
      if (l.keepNode[n]) continue;
      l.keepNode[n] = true;
      if (n < nA) continue;
      const NodeSpec& node = p.nodes[n - nA];
      for (const CESpec& ce : node.ces) todo.push_back(p.resolve(ce.child, node.level));
      for (const APESpec& ape : node.apes) todo.push_back(p.resolve(ape.child, node.level));
    }
  }
  // Elements in a canonical order: drives, nodes with their children, actions.
  size_t total = p.drives.size();
  for (size_t i = 0; i < nN; ++i)
    if (l.keepNode[nA + i]) total += 1 + p.nodes[i].ces.size() + p.nodes[i].apes.size();
  for (size_t i = 0; i < nA; ++i) total += l.keepNode[i];
  l.count = total;

  std::vector<uint32_t> ids;
  const uint32_t max = p.maxId();
  if (p.idMode == 0) {
    for (size_t k = 0; k < total; ++k) ids.push_back(static_cast<uint32_t>(k + 1));
  } else if (p.idMode == 1) {
    for (size_t k = 0; k < total; ++k) ids.push_back(max - static_cast<uint32_t>(k));
  } else {
    std::mt19937 rng(p.idSeed);
    std::set<uint32_t> used;
    while (ids.size() < total) {
      const uint32_t id = 1 + static_cast<uint32_t>(rng() % max);
      if (used.insert(id).second) ids.push_back(id);
    }
  }
  size_t next = 0;
  for (size_t i = 0; i < p.drives.size(); ++i) l.driveId.push_back(ids[next++]);
  l.nodeId.assign(nA + nN, 0);
  l.childId.resize(nN);
  for (size_t i = 0; i < nN; ++i) {
    if (!l.keepNode[nA + i]) continue;
    l.nodeId[nA + i] = ids[next++];
    const size_t c = p.nodes[i].ces.size() + p.nodes[i].apes.size();
    for (size_t k = 0; k < c; ++k) l.childId[i].push_back(ids[next++]);
  }
  for (size_t i = 0; i < nA; ++i)
    if (l.keepNode[i]) l.nodeId[i] = ids[next++];
  return l;
}

}  // namespace

size_t elementCount(const PlanSpec& p) { return layout(p).count; }

std::string planText(const PlanSpec& p) {
  const Layout l = layout(p);
  const size_t nA = p.actions.size(), nN = p.nodes.size();
  size_t count[6] = {};  // AP APE C CE D A, the R I order
  for (size_t i = 0; i < nN; ++i) {
    if (!l.keepNode[nA + i]) continue;
    const NodeSpec& n = p.nodes[i];
    if (n.competence) {
      ++count[2];
      count[3] += n.ces.size();
    } else {
      ++count[0];
      count[1] += n.apes.size();
    }
  }
  count[4] = p.drives.size();
  for (size_t i = 0; i < nA; ++i) count[5] += l.keepNode[i];

  auto sense = [&](const ReleaserSpec& r) { return p.senseOf(r); };
  std::ostringstream drives, nodes, actions;
  for (size_t i = 0; i < p.drives.size(); ++i) {
    const DriveSpec& d = p.drives[i];
    drives << "A D " << l.driveId[i] << ' ' << l.nodeId.at(p.resolve(d.child, 5)) << ' ' << d.priority << ' ' << d.interval << ' '
           << sense(d.releaser) << ' ' << d.releaser.comparator << ' ' << d.releaser.value << ' '
           << d.releaser.hysteresis << ' ' << d.releaser.flexHysteresis << ' ' << d.rampIncrement << ' '
           << d.urgencyMultiplier << ' ' << d.rampInterval << "\n";
  }
  for (size_t i = 0; i < nN; ++i) {
    if (!l.keepNode[nA + i]) continue;
    const NodeSpec& n = p.nodes[i];
    const uint32_t id = l.nodeId[nA + i];
    if (n.competence) {
      nodes << "A C " << id << ' ' << (n.useOR ? 1 : 0) << "\n";
      for (size_t k = 0; k < n.ces.size(); ++k) {
        const CESpec& ce = n.ces[k];
        nodes << "A E " << l.childId[i][k] << ' ' << id << ' ' << l.nodeId.at(p.resolve(ce.child, n.level)) << ' ' << ce.priority << ' '
              << ce.retryLimit << ' ' << sense(ce.releaser) << ' ' << ce.releaser.comparator << ' '
              << ce.releaser.value << ' ' << ce.releaser.hysteresis << ' ' << ce.releaser.flexHysteresis << "\n";
      }
    } else {
      nodes << "A P " << id << "\n";
      for (size_t k = 0; k < n.apes.size(); ++k)
        nodes << "A L " << l.childId[i][k] << ' ' << id << ' ' << l.nodeId.at(p.resolve(n.apes[k].child, n.level)) << ' '
              << n.apes[k].order << "\n";
    }
  }
  for (size_t i = 0; i < nA; ++i)
    if (l.keepNode[i])
      actions << "A A " << l.nodeId[i] << ' ' << p.actionIdOf(p.actions[i]) << ' ' << p.actions[i].value
              << "\n";

  std::ostringstream body;
  body << "R C\n";
  body << "R I " << count[0] + p.slack << ' ' << count[1] + p.slack << ' ' << count[2] + p.slack << ' '
       << count[3] + p.slack << ' ' << count[4] + p.slack << ' ' << count[5] + p.slack << "\n";
  if (p.childrenFirst)
    body << actions.str() << nodes.str() << drives.str();
  else
    body << drives.str() << nodes.str() << actions.str();
  if (!p.monitor.empty()) {
    std::vector<uint32_t> ids = l.driveId;
    for (uint32_t id : l.nodeId)
      if (id) ids.push_back(id);
    for (const auto& c : l.childId) ids.insert(ids.end(), c.begin(), c.end());
    for (const PlanSpec::MonitorSpec& m : p.monitor) {
      body << "M N " << ids[m.pick % ids.size()];
      for (int b = 0; b < 6; ++b) body << ' ' << ((m.flags >> b) & 1);
      body << "\n";
    }
  }
  std::ostringstream out;
  out << "// generated by the property tests (" << p.bits << "-bit IDs)\n";
  std::istringstream lines(body.str());
  for (std::string line; std::getline(lines, line);) out << (p.planPrefix ? "PLAN " : "") << line << "\n";
  return out.str();
}

void showValue(const PlanSpec& p, std::ostream& os) { os << "\n" << planText(p); }

}  // namespace instinct::prop
