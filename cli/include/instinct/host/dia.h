// iVDL drawings (Dia files) to plan text and back: `instinct import` and
// `instinct export`, and `.dia` files wherever a plan file is read.
//
// The conventions are those of the 2016 Dia export: every plan element is a
// "UML - Class" whose stereotype is its kind and whose UML attributes are its
// fields by name; RobotSense / RobotAction classes name sense and action IDs;
// a "UML - Association" runs from a parent (its first handle) to a child (its
// second). Element IDs come from an `ID` attribute where there is one and are
// otherwise numbered from 1 in object order, skipping IDs already taken.
#pragma once
#include <string>

#include "instinct/host/diagnostic.h"
#include "instinct/host/plan_desc.h"

namespace instinct::host {

// True when the bytes are a Dia drawing (gzip-compressed or plain XML)
// rather than plan text.
bool looksLikeDia(const std::string& bytes);

// Converts a drawing (the file's bytes, compressed or not) into plan text:
// R C, R I, the element commands in object order, then PELEM, RSENSE and
// RACTION lines. Strict: any object the 2016 export would have written
// wrongly is an error naming the file, its line and the Dia object, and
// `text` is left empty. Lenient: what the 2016 export wrote, with a warning
// for each such object.
bool importDia(const std::string& bytes, const std::string& file, bool lenient, std::string& text,
               Diagnostics& diags);

// Reads a plan file as plan text: a Dia drawing is imported on the way.
// Everything that loads a plan from a path goes through this.
bool readPlanFile(const std::string& path, std::string& text, Diagnostics& diags, bool lenient = false);

// Writes an iVDL drawing (uncompressed Dia XML) of a plan, laid out by
// Graphviz; every element carries its ID as an `ID` attribute so that
// importDia gives back the same plan. False with a message on failure.
bool exportDia(const PlanDesc& plan, const Names& names, std::string& xml, std::string& error);

}  // namespace instinct::host
