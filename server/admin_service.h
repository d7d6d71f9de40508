#ifndef MIRAGE_SERVER_ADMIN_SERVICE_H_
#define MIRAGE_SERVER_ADMIN_SERVICE_H_

#include "mirage/v1/admin_service.grpc.pb.h"
#include "server/model_reloader.h"

namespace mirage::server {

// mirage.v1.Admin: reloads through the server's ModelReloader (the same path as SIGHUP).
class AdminService final : public v1::Admin::Service {
 public:
  explicit AdminService(ModelReloader* reloader) : reloader_(reloader) {}

  grpc::Status ReloadModels(grpc::ServerContext* context, const v1::ReloadModelsRequest* request,
                            v1::ReloadModelsResponse* response) override;

 private:
  ModelReloader* reloader_;
};

}  // namespace mirage::server

#endif  // MIRAGE_SERVER_ADMIN_SERVICE_H_
