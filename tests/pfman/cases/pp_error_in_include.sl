// An error inside an included file points into that file, with the
// #include line as a note (pfman.diagnostics renders the chain).
#include "pp_bad.h"
// error@pp_bad.h:4: undefined name 'undefined_thing'
surface uses_broken() { Ci = broken(s); }
