#include "mesh/InputError.hpp"
