// Status names and messages, generated from the one list in include/entrain/status.def.
#include "entrain/entrain.h"

extern "C" {

const char* entrain_status_name(int status) {
  switch (status) {
#define ENTRAIN_STATUS(name, value, message) \
  case value:                                \
    return "ENTRAIN_" #name;
#include "entrain/status.def"
#undef ENTRAIN_STATUS
    default:
      return "unknown";
  }
}

const char* entrain_status_message(int status) {
  switch (status) {
#define ENTRAIN_STATUS(name, value, message) \
  case value:                                \
    return message;
#include "entrain/status.def"
#undef ENTRAIN_STATUS
    default:
      return "unknown status code";
  }
}

}  // extern "C"
