#include "adapters/sim/demo_vehicle.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace fovea::adapters::sim {

namespace {

constexpr std::int64_t ms(std::int64_t n) {
    return n * 1'000'000;
}

// Catalog order; the enum names index into kSignals.
enum Index : std::uint32_t {
    EngineSpeed,
    VehicleSpeed,
    ThrottlePosition,
    AcceleratorPedal,
    EngineTorque,
    Gear,
    BoostPressure,
    Lambda,
    FuelRate,
    IntakeAirTemp,
    CoolantTemp,
    OilTemp,
    OilPressure,
    TransmissionTemp,
    ExhaustTemp,
    FanDuty,
    AmbientTemp,
    CabinTemp,
    WheelSpeedFL,
    WheelSpeedFR,
    WheelSpeedRL,
    WheelSpeedRR,
    BrakePressure,
    BrakeSwitch,
    SteeringAngle,
    YawRate,
    LateralAccel,
    LongitudinalAccel,
    AbsActive,
    TyrePressureFL,
    TyrePressureFR,
    TyrePressureRL,
    TyrePressureRR,
    BatteryVoltage,
    AlternatorCurrent,
    FuelLevel,
    Odometer,
    Headlights,
    TurnSignal,
    DoorOpen,
    SeatbeltFastened,
    kCount
};

constexpr std::array<SimSignal, kCount> kSignals{{
    {"engine_speed", "rpm", 0, 8000, ms(10), "Engine crankshaft speed"},
    {"vehicle_speed", "km/h", 0, 250, ms(20), "Vehicle speed over ground"},
    {"throttle_position", "%", 0, 100, ms(10), "Throttle valve opening"},
    {"accelerator_pedal", "%", 0, 100, ms(20), "Accelerator pedal position"},
    {"engine_torque", "N.m", -100, 450, ms(10), "Engine output torque"},
    {"gear", "", 0, 6, ms(100), "Engaged gear (0 = neutral)"},
    {"boost_pressure", "kPa", 80, 260, ms(20), "Intake manifold absolute pressure"},
    {"lambda", "", 0.7, 1.3, ms(50), "Air-fuel equivalence ratio"},
    {"fuel_rate", "l/h", 0, 40, ms(100), "Fuel consumption rate"},
    {"intake_air_temp", "degC", -40, 120, ms(1000), "Intake air temperature"},
    {"coolant_temp", "degC", -40, 150, ms(100), "Engine coolant temperature"},
    {"oil_temp", "degC", -40, 160, ms(100), "Engine oil temperature"},
    {"oil_pressure", "kPa", 0, 700, ms(50), "Engine oil pressure"},
    {"transmission_temp", "degC", -40, 150, ms(500), "Transmission oil temperature"},
    {"exhaust_temp", "degC", 0, 1000, ms(100), "Exhaust gas temperature before the turbine"},
    {"fan_duty", "%", 0, 100, ms(200), "Radiator fan duty cycle"},
    {"ambient_temp", "degC", -40, 60, ms(1000), "Outside air temperature"},
    {"cabin_temp", "degC", -40, 60, ms(1000), "Cabin air temperature"},
    {"wheel_speed_fl", "km/h", 0, 250, ms(10), "Wheel speed, front left"},
    {"wheel_speed_fr", "km/h", 0, 250, ms(10), "Wheel speed, front right"},
    {"wheel_speed_rl", "km/h", 0, 250, ms(10), "Wheel speed, rear left"},
    {"wheel_speed_rr", "km/h", 0, 250, ms(10), "Wheel speed, rear right"},
    {"brake_pressure", "bar", 0, 200, ms(10), "Brake master cylinder pressure"},
    {"brake_switch", "", 0, 1, ms(20), "Brake pedal switch"},
    {"steering_angle", "deg", -540, 540, ms(10), "Steering wheel angle"},
    {"yaw_rate", "deg/s", -100, 100, ms(10), "Yaw rate"},
    {"lateral_accel", "m/s2", -15, 15, ms(10), "Lateral acceleration"},
    {"longitudinal_accel", "m/s2", -15, 15, ms(10), "Longitudinal acceleration"},
    {"abs_active", "", 0, 1, ms(20), "ABS intervention active"},
    {"tyre_pressure_fl", "kPa", 0, 400, ms(1000), "Tyre pressure, front left"},
    {"tyre_pressure_fr", "kPa", 0, 400, ms(1000), "Tyre pressure, front right"},
    {"tyre_pressure_rl", "kPa", 0, 400, ms(1000), "Tyre pressure, rear left"},
    {"tyre_pressure_rr", "kPa", 0, 400, ms(1000), "Tyre pressure, rear right"},
    {"battery_voltage", "V", 0, 16, ms(100), "Battery voltage"},
    {"alternator_current", "A", 0, 150, ms(100), "Alternator output current"},
    {"fuel_level", "%", 0, 100, ms(1000), "Fuel tank level"},
    {"odometer", "km", 0, 1e6, ms(1000), "Odometer"},
    {"headlights", "", 0, 1, ms(500), "Low beam on"},
    {"turn_signal", "", 0, 2, ms(100), "Turn signal (0 off, 1 left, 2 right)"},
    {"door_open", "", 0, 1, ms(500), "Any door open"},
    {"seatbelt_fastened", "", 0, 1, ms(500), "Driver seatbelt fastened"},
}};

// Measurement noise, one standard-ish deviation per signal (0: a discrete signal).
constexpr std::array<double, kCount> kNoise{
    4,   0.1, 0.2,  0.2,  1.5,  0,    0.4,  0.004, 0.05, 0.1, 0.08, 0.08, 3,    0.05,
    1.5, 0,   0.05, 0.05, 0.15, 0.15, 0.15, 0.15,  0.1,  0,   0.3,  0.05, 0.03, 0.03,
    0,   0.3, 0.3,  0.3,  0.3,  0.02, 0.4,  0.02,  0,    0,   0,    0,    0,
};

double smoothstep(double edge0, double edge1, double x) {
    const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}
// 0 outside [a, d], 1 inside [b, c], smooth ramps between.
double plateau(double a, double b, double c, double d, double x) {
    return smoothstep(a, b, x) * (1.0 - smoothstep(c, d, x));
}

// Drive cycle: speed keyframes (s, km/h), smoothly interpolated.
constexpr std::array<std::array<double, 2>, 14> kCycle{{
    {0, 0},
    {8, 0},
    {28, 80},
    {60, 82},
    {75, 115},
    {130, 112},
    {150, 50},
    {168, 48},
    {176, 0},
    {184, 0},
    {196, 45},
    {210, 40},
    {225, 0},
    {240, 0},
}};

double cycle_time(double t_s) {
    const double c = std::fmod(t_s, kCycleSeconds);
    return c < 0 ? c + kCycleSeconds : c;
}

double speed_kmh(double t_s) {
    const double c = cycle_time(t_s);
    for (std::size_t k = 1; k < kCycle.size(); ++k) {
        if (c <= kCycle[k][0]) {
            const double f = smoothstep(kCycle[k - 1][0], kCycle[k][0], c);
            return kCycle[k - 1][1] + f * (kCycle[k][1] - kCycle[k - 1][1]);
        }
    }
    return 0.0;
}

double accel_ms2(double t_s) {
    constexpr double h = 0.05;
    return (speed_kmh(t_s + h) - speed_kmh(t_s - h)) / (2 * h) / 3.6;
}

double grade(double t_s) {
    return 0.06 * plateau(60, 70, 125, 135, cycle_time(t_s));
}
double overheat(double t_s) {
    const double c = cycle_time(t_s);
    return 28.0 * smoothstep(60, 100, c) * (1.0 - smoothstep(130, 175, c));
}

int gear_for(double v) {
    if (v < 1.0) return 0;
    constexpr std::array<double, 5> up{15, 30, 50, 70, 90};
    int g = 1;
    for (double limit : up) g += v >= limit ? 1 : 0;
    return g;
}

double engine_rpm(double t_s) {
    constexpr std::array<double, 7> ratio{0, 13.5, 8.4, 5.8, 4.4, 3.6, 3.0};
    const double v = speed_kmh(t_s);
    const double wheel_rpm = v / 3.6 / (2 * M_PI * 0.31) * 60.0;
    return std::max(800.0, wheel_rpm * ratio[static_cast<std::size_t>(gear_for(v))]);
}

// Road-load torque at the crankshaft, N.m (negative when the engine brakes).
double torque_nm(double t_s) {
    constexpr double mass = 1500, g = 9.81, cda = 0.7, rho = 1.2, crr = 0.012;
    const double v = speed_kmh(t_s) / 3.6;
    const double force = mass * accel_ms2(t_s) + mass * g * grade(t_s) + 0.5 * rho * cda * v * v +
                         (v > 0.1 ? crr * mass * g : 0.0);
    const double power = force * v;  // W
    const double omega = engine_rpm(t_s) * 2 * M_PI / 60.0;
    return std::clamp(25.0 + power / omega, -80.0, 420.0);
}

double throttle_pct(double t_s) {
    return std::clamp((torque_nm(t_s) - 20.0) / 4.0, 0.0, 100.0);
}

double coolant_degc(double t_s) {
    return 90.0 + 0.6 * std::sin(t_s / 17.0) + overheat(t_s);
}

double brake_bar(double t_s) {
    const double a = accel_ms2(t_s);
    return a < -0.4 ? (-a - 0.4) * 30.0 : 0.0;
}

double steering_deg(double t_s) {
    const double c = cycle_time(t_s);
    const double city =
        85.0 * plateau(186, 190, 200, 204, c) * std::sin((c - 186) / 18.0 * 2 * M_PI);
    const double lane_change =
        25.0 * plateau(58, 60, 70, 73, c) * std::sin((c - 58) / 15.0 * 2 * M_PI);
    return 4.0 * std::sin(t_s / 7.3) + city + lane_change;
}

double yaw_rate_dps(double t_s) {
    constexpr double steering_ratio = 16.0, wheelbase = 2.7;
    const double v = speed_kmh(t_s) / 3.6;
    const double road_wheel = steering_deg(t_s) / steering_ratio * M_PI / 180.0;
    return v * std::tan(road_wheel) / wheelbase * 180.0 / M_PI;
}

double tyre_rl_kpa(double t_s) {
    const double c = cycle_time(t_s);
    return 232.0 - 47.0 * smoothstep(20, 70, c) * (1.0 - smoothstep(176, 184, c));
}

// Distance driven since the start of the cycle, km, tabulated once.
double distance_km(double t_s) {
    static const std::vector<double> table = [] {
        std::vector<double> d(static_cast<std::size_t>(kCycleSeconds * 10) + 2, 0.0);
        for (std::size_t i = 1; i < d.size(); ++i)
            d[i] = d[i - 1] + speed_kmh((static_cast<double>(i) - 0.5) / 10.0) / 3600.0 / 10.0;
        return d;
    }();
    const double cycles = std::floor(t_s / kCycleSeconds);
    const double c = cycle_time(t_s) * 10.0;
    const auto i = static_cast<std::size_t>(c);
    const double frac = c - static_cast<double>(i);
    const double in_cycle = table[i] + frac * (table[i + 1] - table[i]);
    return cycles * table[static_cast<std::size_t>(kCycleSeconds * 10)] + in_cycle;
}

// splitmix64: a tiny, well-mixed hash for reproducible noise.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
// Roughly normal (sum of three uniforms), mean 0, standard deviation 1.
double noise(std::uint64_t key) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
        key = mix(key);
        sum += static_cast<double>(key >> 11) * 0x1.0p-53 - 0.5;
    }
    return sum * 2.0;
}

}  // namespace

std::span<const SimSignal> demo_signals() {
    return kSignals;
}

double DemoVehicle::clean_value(std::size_t index, double t) {
    const double c = cycle_time(t);
    const double v = speed_kmh(t);
    switch (static_cast<Index>(index)) {
        case EngineSpeed:
            return engine_rpm(t);
        case VehicleSpeed:
            return v;
        case ThrottlePosition:
            return throttle_pct(t);
        case AcceleratorPedal:
            return std::min(100.0, throttle_pct(t) * 0.95 + 2.0);
        case EngineTorque:
            return torque_nm(t);
        case Gear:
            return gear_for(v);
        case BoostPressure:
            return 100.0 + 1.4 * throttle_pct(t);
        case Lambda:
            return throttle_pct(t) > 85 ? 0.86 : 1.0;
        case FuelRate:
            return 0.8 +
                   std::max(0.0, torque_nm(t)) * engine_rpm(t) * 2 * M_PI / 60.0 / 1000.0 * 0.25;
        case IntakeAirTemp:
            return 24.0 + 0.08 * throttle_pct(t);
        case CoolantTemp:
            return coolant_degc(t);
        case OilTemp:
            return 96.0 + 0.75 * overheat(t - 15.0) + 0.4 * std::sin(t / 23.0);
        case OilPressure:
            return 120.0 + engine_rpm(t) * 0.075 - 1.5 * overheat(t);
        case TransmissionTemp:
            return 80.0 + 0.4 * overheat(t - 25.0);
        case ExhaustTemp:
            return 320.0 + 1.1 * std::max(0.0, torque_nm(t)) + engine_rpm(t) * 0.02;
        case FanDuty:
            return std::clamp((coolant_degc(t) - 92.0) * 7.0, 0.0, 100.0);
        case AmbientTemp:
            return 14.0 + 0.5 * std::sin(t / 300.0);
        case CabinTemp:
            return 21.0 + 0.3 * std::sin(t / 90.0);
        case WheelSpeedFL:
            return v * (1.0 + 0.004 * std::sin(t / 3.1));
        case WheelSpeedFR:
            return v * (1.0 - 0.004 * std::sin(t / 3.1));
        case WheelSpeedRL:
            return v;
        case WheelSpeedRR:
            return v * (1.0 + 0.18 * plateau(90, 105, 150, 158, c));
        case BrakePressure:
            return brake_bar(t);
        case BrakeSwitch:
            return brake_bar(t) > 2.0 ? 1.0 : 0.0;
        case SteeringAngle:
            return steering_deg(t);
        case YawRate:
            return yaw_rate_dps(t);
        case LateralAccel:
            return v / 3.6 * yaw_rate_dps(t) * M_PI / 180.0;
        case LongitudinalAccel:
            return accel_ms2(t) - 9.81 * grade(t) * 0.1;
        case AbsActive:
            return 0.0;
        case TyrePressureFL:
            return 236.0;
        case TyrePressureFR:
            return 234.0;
        case TyrePressureRL:
            return tyre_rl_kpa(t);
        case TyrePressureRR:
            return 233.0;
        case BatteryVoltage:
            return v < 1 ? 13.9 : 14.2;
        case AlternatorCurrent:
            return 32.0 + 0.35 * std::clamp((coolant_degc(t) - 92.0) * 7.0, 0.0, 100.0) +
                   (c >= 100 && c < 200 ? 9.0 : 0.0);
        case FuelLevel:
            return 64.0 - 0.004 * t;
        case Odometer:
            return 48213.0 + distance_km(t);
        case Headlights:
            return c >= 100 && c < 200 ? 1.0 : 0.0;
        case TurnSignal:
            return c >= 57 && c < 61 ? 1.0 : (c >= 71 && c < 74 ? 2.0 : 0.0);
        case DoorOpen:
            return c >= 178 && c < 182 ? 1.0 : 0.0;
        case SeatbeltFastened:
            return c >= 177 && c < 183 ? 0.0 : 1.0;
        case kCount:
            break;
    }
    return 0.0;
}

DemoVehicle::DemoVehicle(std::vector<models::SignalId> ids, std::uint64_t seed,
                         std::int64_t start_ns)
    : ids_(std::move(ids)), seed_(seed), until_ns_(start_ns) {
    for (std::uint32_t i = 0; i < kCount; ++i) {
        // First sample at the next multiple of the period at or after start, staggered by
        // a fixed sub-period phase so that not every message lands on the same tick.
        const std::int64_t period = kSignals[i].period_ns;
        const std::int64_t phase = (i * ms(1)) % period;
        std::int64_t first = (start_ns - phase + period - 1) / period * period + phase;
        if (first < start_ns) first += period;
        due_.push({first, i});
    }
}

double DemoVehicle::noisy_value(std::size_t index, std::int64_t t_ns) const {
    const double t = static_cast<double>(t_ns) * 1e-9;
    double value = clean_value(index, t);
    if (kNoise[index] > 0)
        value += kNoise[index] * noise(seed_ ^ mix(index) ^ static_cast<std::uint64_t>(t_ns));
    return std::clamp(value, kSignals[index].min, kSignals[index].max);
}

void DemoVehicle::generate(std::int64_t until_ns, std::vector<models::Sample>& out) {
    while (!due_.empty() && due_.top().t_ns < until_ns) {
        const Due d = due_.top();
        due_.pop();
        due_.push({d.t_ns + kSignals[d.index].period_ns, d.index});
        const double c = cycle_time(static_cast<double>(d.t_ns) * 1e-9);
        if (d.index == OilPressure && c >= 120.0 && c < 150.0) continue;  // the sender is silent
        out.push_back(
            {d.t_ns, noisy_value(d.index, d.t_ns), ids_[d.index], models::Quality::good()});
    }
    until_ns_ = std::max(until_ns_, until_ns);
}

}  // namespace fovea::adapters::sim
