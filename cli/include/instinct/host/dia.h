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
#include <vector>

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
// With sourceLines, each line of `text` gets the drawing's line of the
// object it came from (0: none).
bool importDia(const std::string& bytes, const std::string& file, bool lenient, std::string& text,
               Diagnostics& diags, std::vector<int>* sourceLines = nullptr);

// Reads a plan file as plan text: a Dia drawing is imported on the way.
// Everything that loads a plan from a path goes through this.
bool readPlanFile(const std::string& path, std::string& text, Diagnostics& diags, bool lenient = false,
                  std::vector<int>* sourceLines = nullptr);

// The name of an import diagnostic's code (E150..E154, W260), "?" for others:
// E150 dia-unreadable (not a drawing, damaged gzip or XML), E151
// dia-link-count (a CE, APE or Drive without exactly one parent or child),
// E152 dia-bad-value (a name no RobotSense/RobotAction defines, a value
// that is no number, an unknown comparator), E153 dia-duplicate (a name or ID
// given twice), E154 dia-bad-name (a name a names line cannot carry),
// W260 dia-ignored (an object or association that is no part of the plan).
const char* importRuleName(const std::string& code);

// Points the diagnostics from index `from` on about `path`'s imported text
// at the drawing's lines instead (no-op for a plan that is no drawing).
void mapToDrawing(Diagnostics& diags, size_t from, const std::string& path, const std::vector<int>& sourceLines);

// Writes an iVDL drawing (uncompressed Dia XML) of a plan, laid out by
// Graphviz; every element carries its ID as an `ID` attribute so that
// importDia gives back the same plan. False with a message on failure.
bool exportDia(const PlanDesc& plan, const Names& names, std::string& xml, std::string& error);

}  // namespace instinct::host
