// Uses the installed library: loads a vehicle file and prints its hover thrust.
#include <cstdio>
#include <mavmpc/model/vehicle_params.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const mavmpc::VehicleParams v = mavmpc::load_vehicle_file(argv[1]);
  std::printf("%s: hover thrust %.3f N\n", v.name.c_str(), v.hover_thrust_n());
  return v.rotors.size() == 6 ? 0 : 1;
}
