#include "sea/link/port_list.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace sea::link {

namespace fs = std::filesystem;

namespace {

std::string read_attr(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  if (!in || !std::getline(in, s)) return {};
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::string PortInfo::describe() const {
  std::string s = path;
  if (usb()) {
    s += "  usb " + vendor_id + ":" + product_id;
    if (!serial.empty()) s += "  serial " + serial;
    std::string name = manufacturer;
    if (!product.empty()) name += (name.empty() ? "" : " ") + product;
    if (!name.empty()) s += "  " + name;
  }
  if (!driver.empty()) s += " (" + driver + ")";
  return s;
}

std::vector<PortInfo> list_ports(const std::string& sys_class_tty) {
  std::vector<PortInfo> ports;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(sys_class_tty, ec)) {
    const fs::path& tty = entry.path();
    const fs::path device_link = tty / "device";
    if (!fs::exists(device_link, ec)) continue;  // virtual terminals, PTYs, console
    const std::string name = tty.filename().string();
    // serial8250 registers 4-32 placeholder ports; only those with a UART behind them have a type.
    const std::string type = read_attr(tty / "type");
    if (name.rfind("ttyS", 0) == 0 && (type.empty() || type == "0")) continue;
    PortInfo info;
    info.path = "/dev/" + name;
    fs::path device = fs::canonical(device_link, ec);
    if (ec) continue;
    fs::path driver = fs::read_symlink(device / "driver", ec);
    if (!ec) info.driver = driver.filename().string();
    ec.clear();
    // The USB device directory (with idVendor) is an ancestor of the interface the tty hangs off.
    for (fs::path p = device; !p.empty() && p != p.root_path(); p = p.parent_path()) {
      if (fs::exists(p / "idVendor", ec)) {
        info.vendor_id = read_attr(p / "idVendor");
        info.product_id = read_attr(p / "idProduct");
        info.serial = read_attr(p / "serial");
        info.manufacturer = read_attr(p / "manufacturer");
        info.product = read_attr(p / "product");
        break;
      }
    }
    ports.push_back(std::move(info));
  }
  std::sort(ports.begin(), ports.end(), [](const PortInfo& a, const PortInfo& b) { return a.path < b.path; });
  return ports;
}

}  // namespace sea::link
