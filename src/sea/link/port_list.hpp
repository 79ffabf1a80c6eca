// Serial port discovery for --list-ports: every tty in /sys/class/tty that has a hardware device behind it,
// with the USB vendor/product id, serial number, manufacturer and product strings when it is a USB device
// (the way to tell two identical adapters apart is the serial number). Legacy 8250 UART slots with no chip
// behind them (type 0) and virtual terminals and PTYs (no device link) are not listed; a sea-sim PTY is
// passed by the path sea-sim prints.
//
// Reads sysfs only; opens no port. The root is a parameter so tests can point it at a fake tree.
#pragma once

#include <string>
#include <vector>

namespace sea::link {

struct PortInfo {
  std::string path;          // /dev/ttyACM0
  std::string driver;        // cdc_acm, ftdi_sio, ... (empty if unknown)
  std::string vendor_id;     // "2e8a" (hex, as sysfs gives it; empty if not USB)
  std::string product_id;    // "000a"
  std::string serial;        // USB iSerial string, if any
  std::string manufacturer;  // USB strings, if any
  std::string product;
  bool usb() const { return !vendor_id.empty(); }
  // One line: "/dev/ttyACM0  usb 2e8a:000a  serial E6614C31  Raspberry Pi Pico (cdc_acm)".
  std::string describe() const;
};

// Ports found under `sys_class_tty`, sorted by path; device paths are "/dev/<name>".
std::vector<PortInfo> list_ports(const std::string& sys_class_tty = "/sys/class/tty");

}  // namespace sea::link
