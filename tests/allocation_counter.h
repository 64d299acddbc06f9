#pragma once
// Number of heap allocations made so far by the test binary that links allocation_counter.cc
// (which replaces the global operator new, in its own translation unit so that no caller
// inlines it).
long allocation_count();
