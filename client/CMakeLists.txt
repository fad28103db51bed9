# The C++ client library (svc::client). Filled in by the client component.
