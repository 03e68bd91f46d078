#include "engine/graph/CaseParams.hpp"
