#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

// `legtune serve`: the tuning interface's HTTP service. A shell over the library: the routes parse
// and check requests, call tuning / assess / io, record in the clinic records and answer JSON
// (docs/api.md). Server owns the listening socket, the records, the baseline preparation, the
// patients' sessions and the event hub.

namespace legtune::server {

struct ServerOptions {
  std::string data = "synthetic";  ///< data set spec (load_dataset)
  std::filesystem::path db;        ///< empty: default_clinic_db_path()
  std::string host = "127.0.0.1";
  int port = 8080;                   ///< 0: any free port
  std::filesystem::path export_dir;  ///< empty: exports/ beside the database
  std::string token;                 ///< empty: none on loopback, generated otherwise
  std::size_t max_body_bytes = 64 * 1024;
  /// Connections open at once (each has a thread of its own while it is open); the next one is
  /// answered 503 and closed.
  std::size_t max_connections = 256;
  /// Event streams open at once (the page opens two per tab); the next one is answered 503.
  std::size_t max_event_streams = 64;
  /// Patients' tuning sessions kept in memory (about 11 MB each, so RSS stays under 500 MB at the
  /// default 32 whatever the number of patients; evicted least recently used first
  /// and rebuilt from the clinic records on demand).
  std::size_t max_patient_sessions = 32;
  /// A request's line and headers must arrive within this (slow clients are closed), its body
  /// within body_deadline_ms after them; an idle keep-alive connection is closed after idle_ms.
  int header_deadline_ms = 10000;
  int body_deadline_ms = 30000;
  int idle_ms = 5000;
};

/// true for an address in 127.0.0.0/8, ::1 (bracketed or not) and the name localhost, decided by
/// parsing the address (127.foo.example is a name, not a loopback address).
bool is_loopback_host(const std::string& host);
/// 32 hex characters from the system's random device.
std::string generate_token();

class Server {
 public:
  /// Opens the clinic records (throws Error naming the file) and sets up the routes. A token is
  /// generated when the host is not a loopback one and none was given.
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds the socket (throws Error when it cannot); returns the port.
  int bind();
  /// Starts preparing the baseline in the background (the server answers meanwhile).
  void start_baseline();
  /// Serves until stop() (blocking).
  void listen();
  /// Binds, starts the baseline and serves on a thread of its own (tests, benchmarks).
  int start_in_background();
  void stop();

  int port() const { return port_; }
  const std::string& token() const;
  /// The address to open in a browser (with #token=… when a token is in force).
  std::string url() const;
  const std::filesystem::path& db_path() const;
  const std::filesystem::path& export_dir() const;
  /// Patients' tuning sessions held in memory now (at most max_patient_sessions unless more are
  /// in use at once).
  std::size_t patient_sessions_in_memory() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace legtune::server
