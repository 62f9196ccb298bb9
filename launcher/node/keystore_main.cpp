// msl-keystore: an SROS2 keystore for our deployments (DDS Security), made with OpenSSL as sros2's
// create_keystore / create_enclave do, with least-privilege permissions per node from topics.hpp.
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "msl/common/topics.hpp"
#include "msl/launcher/deployment.hpp"
#include "msl/security/keystore.hpp"
#include "msl/security/security.hpp"

namespace {

const char* kUsage = R"(usage: msl-keystore COMMAND ...
  create KEYSTORE                          the CA (one ECDSA P-256 CA as identity and permissions CA) and the
                                           signed governance; an existing CA is kept
  enclaves KEYSTORE DEPLOYMENT [--set key=value]...
                                           the keystore if needed, then one enclave per DDS process of the
                                           deployment (/<namespace>/<node name>, as the nodes default to) and
                                           one for msl-launch, each allowed only the topics it publishes and
                                           subscribes (components/common/src/topics.cpp)
  enclave KEYSTORE ENCLAVE [--publish TOPIC]... [--subscribe TOPIC]...
                                           one enclave with these DDS topic names (rt/..., patterns allowed)
  check KEYSTORE ENCLAVE                   the checks every node makes at start-up
Exit code: 0 done; 1 a security error (named); 2 usage or an invalid deployment.
)";

std::optional<std::string> environment(const std::string& name) {
  const char* v = std::getenv(name.c_str());
  return v ? std::optional<std::string>(v) : std::nullopt;
}

void create(const std::string& keystore, const std::string& enclave,
            const msl::security::EnclavePermissions& p) {
  msl::security::create_enclave(keystore, enclave, p);
  std::cout << "msl-keystore: enclave " << enclave << ": publishes " << p.publish.size() << ", subscribes "
            << p.subscribe.size() << " topics\n";
}

int enclaves_of_deployment(const std::string& keystore, const std::string& file,
                           const std::vector<std::pair<std::string, std::string>>& overrides) {
  msl::launcher::LoadOptions options;
  options.overrides = overrides;
  options.getenv = environment;
  const auto loaded = msl::launcher::load_deployment(file, options);
  if (!loaded.errors.empty()) {
    for (const auto& e : loaded.errors) std::cerr << e.text() << "\n";
    return 2;
  }
  const auto& d = loaded.deployment;
  msl::security::create_keystore(keystore);
  const auto endpoints = [](const msl::NodeEndpoints& n, const std::string& ns) {
    return msl::security::EnclavePermissions{msl::node_permission_topics(n, ns, true),
                                             msl::node_permission_topics(n, ns, false)};
  };
  int made = 0;
  for (const auto& p : d.processes) {
    const msl::NodeEndpoints* n = msl::node_endpoints_of(p.executable);
    if (!n || !p.node_options) continue;  // not a DDS process of ours
    std::string name = n->node_name, ns = d.ns, enclave;
    for (const auto& [k, v] : p.params) {
      if (k == "node.name") name = v;
      if (k == "node.namespace") ns = v;
      if (k == "node.enclave") enclave = v;
    }
    if (enclave.empty()) enclave = msl::qualified_name(ns, "/" + name);
    create(keystore, enclave, endpoints(*n, ns));
    ++made;
  }
  create(keystore, msl::qualified_name(d.ns, "/msl_launch"),
         endpoints(*msl::node_endpoints_of("msl-launch"), d.ns));
  std::cout << "msl-keystore: " << keystore << ": " << made + 1 << " enclaves for " << file << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  try {
    const std::string& command = args[0];
    if (command == "create" && args.size() == 2) {
      msl::security::create_keystore(args[1]);
      std::cout << "msl-keystore: keystore " << args[1] << " ready\n";
      return 0;
    }
    if (command == "enclaves" && args.size() >= 3) {
      std::vector<std::pair<std::string, std::string>> overrides;
      for (std::size_t i = 3; i < args.size(); i += 2) {  // --set key=value pairs
        const auto eq = i + 1 < args.size() ? args[i + 1].find('=') : std::string::npos;
        if (args[i] != "--set" || eq == std::string::npos) {
          std::cerr << "msl-keystore: expected --set key=value, got '" << args[i] << "'\n" << kUsage;
          return 2;
        }
        overrides.emplace_back(args[i + 1].substr(0, eq), args[i + 1].substr(eq + 1));
      }
      return enclaves_of_deployment(args[1], args[2], overrides);
    }
    if (command == "enclave" && args.size() >= 3) {
      msl::security::EnclavePermissions p;
      for (std::size_t i = 3; i < args.size(); i += 2) {
        if (i + 1 >= args.size() || (args[i] != "--publish" && args[i] != "--subscribe")) {
          std::cerr << "msl-keystore: expected --publish TOPIC or --subscribe TOPIC, got '" << args[i]
                    << "'\n";
          return 2;
        }
        (args[i] == "--publish" ? p.publish : p.subscribe).push_back(args[i + 1]);
      }
      msl::security::create_keystore(args[1]);
      create(args[1], args[2], p);
      return 0;
    }
    if (command == "check" && args.size() == 3) {
      msl::security::check_enclave(msl::security::enclave_files(args[1], args[2]), std::time(nullptr));
      std::cout << "msl-keystore: enclave " << args[2] << " is usable\n";
      return 0;
    }
  } catch (const msl::security::SecurityError& e) {
    std::cerr << "msl-keystore: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "msl-keystore: " << e.what() << "\n";
    return 1;
  }
  std::cerr << kUsage;
  return 2;
}
