#pragma once
// Raw subscriptions through LCM's C API, for handlers of the form
//   void T::Method(const lcm::ReceiveBuffer* rbuf, const std::string& channel)
// (the nodes decode every message themselves, so decode errors are counted, not printed).
//
// Why not lcm::LCM::subscribe(): LCM 1.3.1's C++ untyped subscription is flagged by
// UndefinedBehaviorSanitizer on every message ("member access within address ... which does
// not point to an object of type 'LCMMHUntypedSubscription' ... invalid vptr", reproduced with
// a ten-line program), which halts the sanitizer build. The C API with a plain function has no
// such cast.

#include <lcm/lcm-cpp.hpp>
#include <string>

namespace steerfeel::lcmio {

template <class T, void (T::*Method)(const ::lcm::ReceiveBuffer*, const std::string&)>
lcm_subscription_t* Subscribe(::lcm::LCM& lcm, const char* channel, T* object) {
  auto callback = [](const lcm_recv_buf_t* rb, const char* ch, void* user) {
    const ::lcm::ReceiveBuffer b{rb->data, rb->data_size, rb->recv_utime};
    (static_cast<T*>(user)->*Method)(&b, std::string(ch));
  };
  return lcm_subscribe(lcm.getUnderlyingLCM(), channel, callback, object);
}

inline void Unsubscribe(::lcm::LCM& lcm, lcm_subscription_t* s) {
  if (s) lcm_unsubscribe(lcm.getUnderlyingLCM(), s);
}

}  // namespace steerfeel::lcmio
