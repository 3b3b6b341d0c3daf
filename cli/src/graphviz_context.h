// One Graphviz context for the whole process (instinct_host internal).
// Graphviz 2.42's text layout keeps a pointer into a context's font cache
// after gvFreeContext, so a second context in one process reads freed
// memory; the context is therefore made once and never freed.
#pragma once
#include <graphviz/gvc.h>

namespace instinct::host {
GVC_t* graphvizContext();
}
