name: x
namespace: ${NAMESPACE:}
processes:
  - {name: a, executable: /bin/true}
