// gtamp-predicates: a thin main over the service library.
#include "gtamp/service/daemon.hpp"

int main(int argc, char** argv) { return gtamp::service::run_daemon("predicates", argc, argv); }
