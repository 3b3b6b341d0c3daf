// Writing iVDL drawings (Dia files) of plans: `instinct export`. Graphviz's
// dot lays the hierarchy out; the drawing uses the 2016 conventions, plus an
// `ID` attribute on every element so that importing it gives back the plan.
#include "graphviz_context.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "instinct/host/dia.h"

namespace instinct::host {

namespace {

const char* const kComparatorWords[] = {"EQ", "NE", "GT", "LT", "TR", "FL"};

// The drawn attributes of a kind after id (and parent/child), by the 2016
// names, in the order of the kind's `A` command fields from `first`.
struct Drawn {
  std::vector<const char*> names;
  size_t first;  // field index of names[0]
};
Drawn drawnFields(Kind k) {
  switch (k) {
    case Kind::Drive:
      return {{"Priority", "Interval", "Sense", "Comparator", "SenseValue", "SenseHysteresis",
               "SenseFlexLatchHysteresis", "RampIncrement", "UrgencyMultiplier", "RampInterval"},
              drive_field::priority};
    case Kind::Competence: return {{"UseORWithinCEGroup"}, competence_field::useOR};
    case Kind::CompetenceElement:
      return {{"Priority", "RetryLimit", "Sense", "Comparator", "SenseValue", "SenseHysteresis",
               "SenseFlexLatchHysteresis"},
              ce_field::priority};
    case Kind::ActionPatternElement: return {{"Order"}, ape_field::order};
    case Kind::Action: return {{"Action", "ActionValue"}, action_field::actionID};
    case Kind::ActionPattern: return {{}, 1};
  }
  return {{}, 1};
}

// Fill colours by kind (Dia: #rrggbb).
const char* fillOf(Kind k) {
  switch (k) {
    case Kind::Drive: return "#f9c74f";
    case Kind::Competence: return "#90be6d";
    case Kind::CompetenceElement: return "#c7e9b0";
    case Kind::ActionPattern: return "#74a9cf";
    case Kind::ActionPatternElement: return "#bdd7ee";
    case Kind::Action: return "#f4a3a3";
  }
  return "#ffffff";
}

struct Box {
  std::string diaId, name, stereotype, fill;
  std::vector<std::pair<std::string, std::string>> attrs;
  double x = 0, y = 0, w = 0, h = 0;  // cm, top-left corner
};

void sizeBox(Box& b) {
  size_t chars = b.stereotype.size() + 4;
  chars = std::max(chars, b.name.size() * 11 / 10);
  for (const auto& a : b.attrs) chars = std::max(chars, a.first.size() + a.second.size() + 4);
  b.w = 0.6 + 0.31 * static_cast<double>(chars);
  b.h = 1.65 + 0.5 * static_cast<double>(b.attrs.size());
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

// <dia:attribute name="n"><dia:TYPE val="v"/></dia:attribute>
void valAttr(pugi::xml_node parent, const char* name, const char* type, const std::string& v) {
  pugi::xml_node a = parent.append_child("dia:attribute");
  a.append_attribute("name") = name;
  a.append_child(type).append_attribute("val") = v.c_str();
}
void strAttr(pugi::xml_node parent, const char* name, const std::string& v) {
  pugi::xml_node a = parent.append_child("dia:attribute");
  a.append_attribute("name") = name;
  a.append_child("dia:string").append_child(pugi::node_pcdata).set_value(("#" + v + "#").c_str());
}
void fontAttr(pugi::xml_node parent, const char* name, const char* family, const char* style, const char* font) {
  pugi::xml_node a = parent.append_child("dia:attribute");
  a.append_attribute("name") = name;
  pugi::xml_node f = a.append_child("dia:font");
  f.append_attribute("family") = family;
  f.append_attribute("style") = style;
  f.append_attribute("name") = font;
}

void writeClass(pugi::xml_node layer, const Box& b) {
  pugi::xml_node o = layer.append_child("dia:object");
  o.append_attribute("type") = "UML - Class";
  o.append_attribute("version") = "0";
  o.append_attribute("id") = b.diaId.c_str();
  const std::string corner = num(b.x) + "," + num(b.y);
  valAttr(o, "obj_pos", "dia:point", corner);
  valAttr(o, "obj_bb", "dia:rectangle", corner + ";" + num(b.x + b.w) + "," + num(b.y + b.h));
  valAttr(o, "elem_corner", "dia:point", corner);
  valAttr(o, "elem_width", "dia:real", num(b.w));
  valAttr(o, "elem_height", "dia:real", num(b.h));
  strAttr(o, "name", b.name);
  strAttr(o, "stereotype", b.stereotype);
  strAttr(o, "comment", "");
  valAttr(o, "abstract", "dia:boolean", "false");
  valAttr(o, "suppress_attributes", "dia:boolean", "false");
  valAttr(o, "suppress_operations", "dia:boolean", "false");
  valAttr(o, "visible_attributes", "dia:boolean", "true");
  valAttr(o, "visible_operations", "dia:boolean", "false");
  valAttr(o, "visible_comments", "dia:boolean", "false");
  valAttr(o, "wrap_operations", "dia:boolean", "true");
  valAttr(o, "wrap_after_char", "dia:int", "40");
  valAttr(o, "comment_line_length", "dia:int", "17");
  valAttr(o, "comment_tagging", "dia:boolean", "false");
  valAttr(o, "line_width", "dia:real", "0.05");
  valAttr(o, "line_color", "dia:color", "#000000");
  valAttr(o, "fill_color", "dia:color", b.fill);
  valAttr(o, "text_color", "dia:color", "#000000");
  fontAttr(o, "normal_font", "monospace", "0", "Courier");
  fontAttr(o, "abstract_font", "monospace", "0", "Courier");
  fontAttr(o, "polymorphic_font", "monospace", "0", "Courier");
  fontAttr(o, "classname_font", "sans", "80", "Helvetica-Bold");
  fontAttr(o, "abstract_classname_font", "sans", "0", "Helvetica");
  fontAttr(o, "comment_font", "sans", "0", "Helvetica");
  valAttr(o, "normal_font_height", "dia:real", "0.5");
  valAttr(o, "polymorphic_font_height", "dia:real", "0.5");
  valAttr(o, "abstract_font_height", "dia:real", "0.5");
  valAttr(o, "classname_font_height", "dia:real", "0.55");
  valAttr(o, "abstract_classname_font_height", "dia:real", "0.5");
  valAttr(o, "comment_font_height", "dia:real", "0.4");
  pugi::xml_node attrs = o.append_child("dia:attribute");
  attrs.append_attribute("name") = "attributes";
  for (const auto& [name, value] : b.attrs) {
    pugi::xml_node c = attrs.append_child("dia:composite");
    c.append_attribute("type") = "umlattribute";
    strAttr(c, "name", name);
    strAttr(c, "type", "");
    strAttr(c, "value", value);
    strAttr(c, "comment", "");
    valAttr(c, "visibility", "dia:enum", "0");
    valAttr(c, "abstract", "dia:boolean", "false");
    valAttr(c, "class_scope", "dia:boolean", "false");
  }
  o.append_child("dia:attribute").append_attribute("name") = "operations";
  valAttr(o, "template", "dia:boolean", "false");
  o.append_child("dia:attribute").append_attribute("name") = "templates";
}

// An association from the bottom middle of `from` (connection point 6) to
// the top middle of `to` (point 1), routed down, across and down.
void writeAssociation(pugi::xml_node layer, const std::string& diaId, const Box& from, const Box& to) {
  pugi::xml_node o = layer.append_child("dia:object");
  o.append_attribute("type") = "UML - Association";
  o.append_attribute("version") = "2";
  o.append_attribute("id") = diaId.c_str();
  strAttr(o, "name", "");
  valAttr(o, "direction", "dia:enum", "1");
  valAttr(o, "show_direction", "dia:boolean", "false");
  valAttr(o, "assoc_type", "dia:enum", "1");
  strAttr(o, "role_a", "");
  strAttr(o, "multipicity_a", "");
  valAttr(o, "visibility_a", "dia:enum", "3");
  valAttr(o, "show_arrow_a", "dia:boolean", "false");
  strAttr(o, "role_b", "");
  strAttr(o, "multipicity_b", "");
  valAttr(o, "visibility_b", "dia:enum", "3");
  valAttr(o, "show_arrow_b", "dia:boolean", "true");
  const double x0 = from.x + from.w / 2, y0 = from.y + from.h, x1 = to.x + to.w / 2, y1 = to.y;
  const double ym = (y0 + y1) / 2;
  valAttr(o, "obj_pos", "dia:point", num(x0) + "," + num(y0));
  valAttr(o, "obj_bb", "dia:rectangle",
          num(std::min(x0, x1) - 0.5) + "," + num(std::min(y0, y1) - 0.5) + ";" + num(std::max(x0, x1) + 0.5) + "," +
              num(std::max(y0, y1) + 0.5));
  pugi::xml_node pts = o.append_child("dia:attribute");
  pts.append_attribute("name") = "orth_points";
  for (const std::string& p : {num(x0) + "," + num(y0), num(x0) + "," + num(ym), num(x1) + "," + num(ym),
                               num(x1) + "," + num(y1)})
    pts.append_child("dia:point").append_attribute("val") = p.c_str();
  pugi::xml_node orient = o.append_child("dia:attribute");
  orient.append_attribute("name") = "orth_orient";
  for (const char* v : {"1", "0", "1"}) orient.append_child("dia:enum").append_attribute("val") = v;
  valAttr(o, "orth_autoroute", "dia:boolean", "false");
  valAttr(o, "text_colour", "dia:color", "#000000");
  valAttr(o, "line_colour", "dia:color", "#000000");
  pugi::xml_node cs = o.append_child("dia:connections");
  pugi::xml_node c0 = cs.append_child("dia:connection");
  c0.append_attribute("handle") = "0";
  c0.append_attribute("to") = from.diaId.c_str();
  c0.append_attribute("connection") = "6";
  pugi::xml_node c1 = cs.append_child("dia:connection");
  c1.append_attribute("handle") = "1";
  c1.append_attribute("to") = to.diaId.c_str();
  c1.append_attribute("connection") = "1";
}

struct StringWriter : pugi::xml_writer {
  std::string out;
  void write(const void* data, size_t size) override { out.append(static_cast<const char*>(data), size); }
};

// One name for one ID in each table: import would refuse a drawing with two
// objects of one name.
bool uniqueNames(const std::map<uint32_t, std::string>& table, const char* what, std::string& error) {
  std::map<std::string, uint32_t> seen;
  for (const auto& [id, name] : table) {
    auto [it, fresh] = seen.emplace(name, id);
    if (!fresh) {
      error = std::string("the ") + what + " name '" + name + "' is given to both " + std::to_string(it->second) +
              " and " + std::to_string(id) + ": a drawing needs distinct names";
      return false;
    }
  }
  return true;
}

// Lays the element boxes out with Graphviz dot (top to bottom, parents above
// children, siblings in run order); returns the drawing's width in cm.
double layOut(const PlanDesc& plan, std::map<uint32_t, Box>& boxes,
              const std::vector<std::pair<uint32_t, uint32_t>>& links, std::string& error) {
  GVC_t* gvc = graphvizContext();
  Agraph_t* g = agopen(const_cast<char*>("plan"), Agdirected, nullptr);
  agattr(g, AGRAPH, const_cast<char*>("rankdir"), const_cast<char*>("TB"));
  agattr(g, AGRAPH, const_cast<char*>("nodesep"), const_cast<char*>("0.25"));
  agattr(g, AGRAPH, const_cast<char*>("ranksep"), const_cast<char*>("0.8"));
  agattr(g, AGRAPH, const_cast<char*>("ordering"), const_cast<char*>("out"));
  agattr(g, AGNODE, const_cast<char*>("shape"), const_cast<char*>("box"));
  agattr(g, AGNODE, const_cast<char*>("fixedsize"), const_cast<char*>("true"));
  agattr(g, AGNODE, const_cast<char*>("width"), const_cast<char*>("1"));
  agattr(g, AGNODE, const_cast<char*>("height"), const_cast<char*>("1"));
  agattr(g, AGNODE, const_cast<char*>("label"), const_cast<char*>(""));
  std::map<uint32_t, Agnode_t*> nodes;
  for (const ElementDesc& e : plan.elements) {
    const Box& b = boxes.at(e.id());
    std::string name = "e" + std::to_string(e.id());
    Agnode_t* n = agnode(g, &name[0], 1);
    std::string w = num(b.w / 2.54), h = num(b.h / 2.54);
    agsafeset(n, const_cast<char*>("width"), &w[0], const_cast<char*>("1"));
    agsafeset(n, const_cast<char*>("height"), &h[0], const_cast<char*>("1"));
    nodes[e.id()] = n;
  }
  for (const auto& [from, to] : links) agedge(g, nodes.at(from), nodes.at(to), nullptr, 1);
  // The drives side by side on top, highest priority on the left.
  std::vector<const ElementDesc*> drives = plan.ofKind(Kind::Drive);
  std::stable_sort(drives.begin(), drives.end(), [](const ElementDesc* a, const ElementDesc* b) {
    return (*a)[drive_field::priority] > (*b)[drive_field::priority];
  });
  if (drives.size() > 1) {
    Agraph_t* top = agsubg(g, const_cast<char*>("drives"), 1);
    agsafeset(top, const_cast<char*>("rank"), const_cast<char*>("same"), const_cast<char*>(""));
    for (size_t i = 0; i < drives.size(); ++i) {
      agsubnode(top, nodes.at(drives[i]->id()), 1);
      if (i) agedge(top, nodes.at(drives[i - 1]->id()), nodes.at(drives[i]->id()), nullptr, 1);
    }
  }
  double width = 0;
  if (gvLayout(gvc, g, "dot") != 0) {
    error = "Graphviz could not lay the plan out";
  } else {
    const double top = GD_bb(g).UR.y;
    const double k = 2.54 / 72.0;  // points to cm
    for (auto& [id, n] : nodes) {
      Box& b = boxes.at(id);
      b.x = 1.0 + ND_coord(n).x * k - b.w / 2;
      b.y = 1.0 + (top - ND_coord(n).y) * k - b.h / 2;
    }
    width = GD_bb(g).UR.x * k;
    gvFreeLayout(gvc, g);
  }
  agclose(g);
  return error.empty() ? width : -1;
}

}  // namespace

bool exportDia(const PlanDesc& plan, const Names& names, std::string& xml, std::string& error) {
  if (!uniqueNames(names.senses, "sense", error) || !uniqueNames(names.actions, "action", error)) return false;
  std::map<uint32_t, std::string> elementNames;
  for (const ElementDesc& e : plan.elements) {
    auto it = names.elements.find(e.id());
    if (it != names.elements.end()) elementNames[e.id()] = it->second;
  }
  if (!uniqueNames(elementNames, "element", error)) return false;

  // The boxes, in plan order.
  std::map<uint32_t, Box> boxes;
  int next = 0;
  for (const ElementDesc& e : plan.elements) {
    Box b;
    b.diaId = "O" + std::to_string(next++);
    b.name = elementNames.count(e.id()) ? elementNames[e.id()] : "";
    b.stereotype = kindName(e.kind);
    b.stereotype.erase(std::remove(b.stereotype.begin(), b.stereotype.end(), ' '), b.stereotype.end());
    b.fill = fillOf(e.kind);
    b.attrs.push_back({"ID", std::to_string(e.id())});
    const Drawn d = drawnFields(e.kind);
    for (size_t i = 0; i < d.names.size(); ++i) {
      const std::string attr = d.names[i];
      const int32_t v = e[static_cast<int>(d.first + i)];
      std::string text = std::to_string(v);
      if (attr == "Sense" && names.senses.count(static_cast<uint32_t>(v))) text = names.senses.at(static_cast<uint32_t>(v));
      if (attr == "Action" && names.actions.count(static_cast<uint32_t>(v)))
        text = names.actions.at(static_cast<uint32_t>(v));
      if (attr == "Comparator" && v >= 0 && v < 6) text = kComparatorWords[v];
      b.attrs.push_back({attr, text});
    }
    sizeBox(b);
    boxes[e.id()] = b;
  }
  if (boxes.size() != plan.elements.size()) {
    error = "the plan has duplicate element IDs";
    return false;
  }

  // Parent -> child links, siblings in run order (stable: plan order on ties).
  std::vector<std::pair<uint32_t, uint32_t>> links;
  const auto has = [&](int32_t id) { return id > 0 && boxes.count(static_cast<uint32_t>(id)); };
  std::vector<const ElementDesc*> ces = plan.ofKind(Kind::CompetenceElement), apes = plan.ofKind(Kind::ActionPatternElement);
  std::stable_sort(ces.begin(), ces.end(), [](const ElementDesc* a, const ElementDesc* b) {
    return (*a)[ce_field::priority] > (*b)[ce_field::priority];
  });
  std::stable_sort(apes.begin(), apes.end(), [](const ElementDesc* a, const ElementDesc* b) {
    return (*a)[ape_field::order] < (*b)[ape_field::order];
  });
  for (const ElementDesc* d : plan.ofKind(Kind::Drive))
    if (has((*d)[drive_field::child])) links.push_back({d->id(), static_cast<uint32_t>((*d)[drive_field::child])});
  for (const ElementDesc* e : ces) {
    if (has((*e)[ce_field::parent])) links.push_back({static_cast<uint32_t>((*e)[ce_field::parent]), e->id()});
    if (has((*e)[ce_field::child])) links.push_back({e->id(), static_cast<uint32_t>((*e)[ce_field::child])});
  }
  for (const ElementDesc* e : apes) {
    if (has((*e)[ape_field::parent])) links.push_back({static_cast<uint32_t>((*e)[ape_field::parent]), e->id()});
    if (has((*e)[ape_field::child])) links.push_back({e->id(), static_cast<uint32_t>((*e)[ape_field::child])});
  }
  // Every reference must resolve: a drawing can only show a link to a box.
  for (const ElementDesc& e : plan.elements) {
    std::vector<int> refs;
    if (e.kind == Kind::Drive) refs = {drive_field::child};
    if (e.kind == Kind::CompetenceElement) refs = {ce_field::parent, ce_field::child};
    if (e.kind == Kind::ActionPatternElement) refs = {ape_field::parent, ape_field::child};
    for (int f : refs)
      if (!has(e[f])) {
        error = std::string(kindName(e.kind)) + " " + std::to_string(e.id()) + ": its " + fieldName(e.kind, static_cast<size_t>(f)) + " " +
                std::to_string(e[f]) + " is no element of the plan";
        return false;
      }
  }

  const double width = layOut(plan, boxes, links, error);
  if (width < 0) return false;
  double bottom = 0;
  for (const auto& [id, b] : boxes) bottom = std::max(bottom, b.y + b.h);

  // Senses, then actions, in rows below the hierarchy.
  std::vector<Box> named;
  double x = 1, y = bottom + 2, rowH = 0;
  const double rowW = std::max(width, 40.0);
  for (int pass = 0; pass < 2; ++pass) {
    const auto& table = pass == 0 ? names.senses : names.actions;
    for (const auto& [id, name] : table) {
      Box b;
      b.diaId = "O" + std::to_string(next++);
      b.name = name;
      b.stereotype = pass == 0 ? "RobotSense" : "RobotAction";
      b.fill = pass == 0 ? "#d9d9d9" : "#f56d6d";
      b.attrs.push_back({pass == 0 ? "SenseID" : "ActionID", std::to_string(id)});
      sizeBox(b);
      if (x + b.w > rowW + 1 && x > 1) {
        x = 1;
        y += rowH + 0.5;
        rowH = 0;
      }
      b.x = x;
      b.y = y;
      x += b.w + 0.5;
      rowH = std::max(rowH, b.h);
      named.push_back(b);
    }
    x = 1;
    y += rowH + 1;
    rowH = 0;
  }

  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node diagram = doc.append_child("dia:diagram");
  diagram.append_attribute("xmlns:dia") = "http://www.lysator.liu.se/~alla/dia/";
  pugi::xml_node data = diagram.append_child("dia:diagramdata");
  valAttr(data, "background", "dia:color", "#ffffff");
  pugi::xml_node layer = diagram.append_child("dia:layer");
  layer.append_attribute("name") = "Background";
  layer.append_attribute("visible") = "true";
  layer.append_attribute("active") = "true";
  for (const ElementDesc& e : plan.elements) writeClass(layer, boxes.at(e.id()));
  for (const Box& b : named) writeClass(layer, b);
  for (const auto& [from, to] : links)
    writeAssociation(layer, "O" + std::to_string(next++), boxes.at(from), boxes.at(to));
  StringWriter w;
  doc.save(w, "  ");
  xml = std::move(w.out);
  return true;
}

}  // namespace instinct::host
