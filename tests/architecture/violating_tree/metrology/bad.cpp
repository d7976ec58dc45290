// Fixture for architecture:guard_detects_violation: a core source that prints.
#include <iostream>
