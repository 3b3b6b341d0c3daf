// SPEC §1 and §2: the plan as a tree of objects, its initial runtime state,
// and the Model's public face (setters, the state report).
#include "tree.h"

namespace instinct::model {

namespace {

Releaser releaserOf(const host::ElementDesc& e, int senseID, int comparator, int senseValue, int hysteresis,
                    int flexHysteresis) {
  Releaser r;
  r.senseID = static_cast<uint32_t>(e[senseID]);
  r.comparator = static_cast<uint32_t>(e[comparator]);
  r.senseValue = e[senseValue];
  r.hysteresis = e[hysteresis];
  r.flexLatchHysteresis = e[flexHysteresis];
  return r;
}

uint32_t u(const host::ElementDesc& e, int field) { return static_cast<uint32_t>(e[field]); }

// §1: "A child is always an Action, an Action Pattern or a Competence." A
// reference to anything else (or to nothing) is no child (§5 step 2).
bool canBeChild(const Element* e) {
  return e && (e->kind == Kind::Action || e->kind == Kind::ActionPattern || e->kind == Kind::Competence);
}

}  // namespace

Model::Impl::Impl(const host::PlanDesc& plan) : MAX(plan.maxId()) {
  using namespace host;
  // First every element with its own fields, in plan order ...
  for (const ElementDesc& e : plan.elements) {
    switch (e.kind) {
      case Kind::Drive: {
        auto d = std::make_unique<Drive>(e.id());
        d->priority = u(e, drive_field::priority);
        d->interval = u(e, drive_field::interval);
        d->releaser = releaserOf(e, drive_field::senseID, drive_field::comparator, drive_field::senseValue,
                                 drive_field::hysteresis, drive_field::flexHysteresis);
        d->rampIncrement = u(e, drive_field::rampIncrement);
        d->urgencyMultiplier = u(e, drive_field::urgencyMultiplier);
        d->rampInterval = u(e, drive_field::rampInterval);
        d->runtimePriority = d->priority;  // §2: initially = priority
        drives.push_back(d.get());
        elements.push_back(std::move(d));
        break;
      }
      case Kind::Competence: {
        auto c = std::make_unique<Competence>(e.id());
        c->useOR = e[competence_field::useOR] != 0;
        elements.push_back(std::move(c));
        break;
      }
      case Kind::CompetenceElement: {
        auto ce = std::make_unique<CompetenceElement>(e.id());
        ce->priority = u(e, ce_field::priority);
        ce->retryLimit = u(e, ce_field::retryLimit);
        ce->releaser = releaserOf(e, ce_field::senseID, ce_field::comparator, ce_field::senseValue,
                                  ce_field::hysteresis, ce_field::flexHysteresis);
        elements.push_back(std::move(ce));
        break;
      }
      case Kind::ActionPattern: elements.push_back(std::make_unique<ActionPattern>(e.id())); break;
      case Kind::ActionPatternElement: {
        auto ape = std::make_unique<ActionPatternElement>(e.id());
        ape->order = u(e, ape_field::order);
        elements.push_back(std::move(ape));
        break;
      }
      case Kind::Action: {
        auto a = std::make_unique<Action>(e.id());
        a->actionID = u(e, action_field::actionID);
        a->actionValue = e[action_field::actionValue];
        elements.push_back(std::move(a));
        break;
      }
    }
  }
  // ... then the references: children, and each CE / APE into its parent's
  // list, in plan order.
  for (const ElementDesc& e : plan.elements) {
    Element* self = find(e.id());
    switch (e.kind) {
      case Kind::Drive: {
        Element* child = find(u(e, drive_field::child));
        static_cast<Drive*>(self)->child = canBeChild(child) ? child : nullptr;
        break;
      }
      case Kind::CompetenceElement: {
        auto* ce = static_cast<CompetenceElement*>(self);
        Element* child = find(u(e, ce_field::child));
        ce->child = canBeChild(child) ? child : nullptr;
        Element* parent = find(u(e, ce_field::parent));
        if (parent && parent->kind == Kind::Competence) {
          ce->parent = static_cast<Competence*>(parent);
          ce->parent->elements.push_back(ce);
        }
        break;
      }
      case Kind::ActionPatternElement: {
        auto* ape = static_cast<ActionPatternElement*>(self);
        Element* child = find(u(e, ape_field::child));
        ape->child = canBeChild(child) ? child : nullptr;
        Element* parent = find(u(e, ape_field::parent));
        if (parent && parent->kind == Kind::ActionPattern) {
          ape->parent = static_cast<ActionPattern*>(parent);
          ape->parent->elements.push_back(ape);
        }
        break;
      }
      default: break;
    }
  }
}

// The element with this ID, or null ("ID 0 means none", §1).
Element* Model::Impl::find(uint32_t id) const {
  if (id == 0) return nullptr;
  for (const auto& e : elements)
    if (e->id == id) return e.get();
  return nullptr;
}

// ------------------------------------------------------------------ Model

Model::Model(const host::PlanDesc& plan) : impl_(std::make_unique<Impl>(plan)) {}
Model::~Model() = default;

void Model::setEnv(const Env& env) { impl_->env = env; }
void Model::attachMonitor(const Monitor* monitor) { impl_->monitor = monitor; }
void Model::setGlobalMonitorFlags(uint8_t flags) { impl_->globalFlags = flags & kAllEvents; }
void Model::setMonitorFlags(uint32_t elementId, uint8_t flags) {
  if (Element* e = impl_->find(elementId)) e->monitorFlags = flags & kAllEvents;
}
uint8_t Model::globalMonitorFlags() const { return impl_->globalFlags; }
uint8_t Model::monitorFlags(uint32_t elementId) const {
  const Element* e = impl_->find(elementId);
  return e ? e->monitorFlags : 0;
}

Status Model::runPlan() { return impl_->runPlan(); }
void Model::processTimers(uint16_t t) { impl_->processTimers(t); }

// §11: "the host program can, between plan cycles, read and set a Drive's
// `priority` and its `runtimePriority`". Both are as wide as an ID (§1): the
// value is taken modulo MAX + 1, as a store into an ID-wide field would.
void Model::setDrivePriority(uint32_t driveId, uint32_t p) {
  Element* e = impl_->find(driveId);
  if (e && e->kind == Kind::Drive) static_cast<Drive*>(e)->priority = p & impl_->MAX;
}
void Model::setRuntimeDrivePriority(uint32_t driveId, uint32_t p) {
  Element* e = impl_->find(driveId);
  if (e && e->kind == Kind::Drive) static_cast<Drive*>(e)->runtimePriority = p & impl_->MAX;
}
uint32_t Model::drivePriority(uint32_t driveId) const {
  const Element* e = impl_->find(driveId);
  return e && e->kind == Kind::Drive ? static_cast<const Drive*>(e)->priority : 0;
}
uint32_t Model::runtimeDrivePriority(uint32_t driveId) const {
  const Element* e = impl_->find(driveId);
  return e && e->kind == Kind::Drive ? static_cast<const Drive*>(e)->runtimePriority : 0;
}

// §2, element by element, as host::ElementState names it.
host::PlanState Model::state() const {
  host::PlanState out;
  for (const auto& element : impl_->elements) {
    host::ElementState s;
    s.kind = element->kind;
    s.id = element->id;
    s.executions = element->executions;
    s.successes = element->successes;
    switch (element->kind) {
      case Kind::Drive: {
        const auto& d = static_cast<const Drive&>(*element);
        s.status = d.status;
        s.priority = d.priority;
        s.runtimePriority = d.runtimePriority;
        s.intervalCounter = d.intervalCounter;
        s.rampCounter = d.rampCounter;
        s.latched = d.releaser.latched;
        break;
      }
      case Kind::CompetenceElement: {
        const auto& ce = static_cast<const CompetenceElement&>(*element);
        s.ceState = ce.state;
        s.retryCount = ce.retryCount;
        s.latched = ce.releaser.latched;
        break;
      }
      case Kind::Competence: {
        const auto& c = static_cast<const Competence&>(*element);
        s.current = c.current ? c.current->id : 0;
        break;
      }
      case Kind::ActionPattern: {
        const auto& ap = static_cast<const ActionPattern&>(*element);
        s.current = ap.current ? ap.current->id : 0;
        break;
      }
      case Kind::ActionPatternElement:
        s.apeState = static_cast<const ActionPatternElement&>(*element).state;
        break;
      case Kind::Action: s.checkForComplete = static_cast<const Action&>(*element).checkForComplete; break;
    }
    out.elements[s.id] = s;
  }
  return out;
}

}  // namespace instinct::model
