#include "sea/link/port_list.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sea::link {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << s << "\n";
}

// A miniature /sys: devices/ holds a USB device with a CDC interface and a legacy UART slot; class/tty has
// the links sysfs would have.
struct FakeSys {
  fs::path root;
  FakeSys() {
    root = fs::temp_directory_path() / ("sea_port_list_" + std::to_string(::getpid()));
    fs::remove_all(root);
    const fs::path usb = root / "devices/usb1/1-1";
    write(usb / "idVendor", "2e8a");
    write(usb / "idProduct", "000a");
    write(usb / "serial", "E6614C31");
    write(usb / "manufacturer", "Raspberry Pi");
    write(usb / "product", "Pico");
    const fs::path intf = usb / "1-1:1.0";
    fs::create_directories(intf);
    fs::create_directories(root / "drivers/cdc_acm");
    fs::create_directory_symlink(root / "drivers/cdc_acm", intf / "driver");
    fs::create_directories(root / "class/tty/ttyACM0");
    fs::create_directory_symlink(intf, root / "class/tty/ttyACM0/device");
    // A legacy 8250 slot without a chip (type 0): not a port anyone can use.
    const fs::path uart = root / "devices/platform/serial8250";
    fs::create_directories(uart);
    fs::create_directories(root / "class/tty/ttyS3");
    fs::create_directory_symlink(uart, root / "class/tty/ttyS3/device");
    write(root / "class/tty/ttyS3/type", "0");
    // A virtual terminal: no device link.
    fs::create_directories(root / "class/tty/tty1");
  }
  ~FakeSys() { fs::remove_all(root); }
};

TEST(PortList, ListsAUsbPortWithVendorProductAndSerial) {
  FakeSys sys;
  auto ports = list_ports((sys.root / "class/tty").string());
  ASSERT_EQ(ports.size(), 1u);
  EXPECT_EQ(ports[0].path, "/dev/ttyACM0");
  EXPECT_EQ(ports[0].vendor_id, "2e8a");
  EXPECT_EQ(ports[0].product_id, "000a");
  EXPECT_EQ(ports[0].serial, "E6614C31");
  EXPECT_EQ(ports[0].driver, "cdc_acm");
  const std::string line = ports[0].describe();
  EXPECT_NE(line.find("2e8a:000a"), std::string::npos) << line;
  EXPECT_NE(line.find("E6614C31"), std::string::npos) << line;
  EXPECT_NE(line.find("Raspberry Pi Pico"), std::string::npos) << line;
}

TEST(PortList, ReturnsNothingForAMissingSysfs) { EXPECT_TRUE(list_ports("/nonexistent/sys/class/tty").empty()); }

}  // namespace
}  // namespace sea::link
