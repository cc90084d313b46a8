// mcvReaderErrors.h -- captures the VTK errors a reader reports, so that they can be returned as
// one clear message instead of being printed half-way through a pipeline.
#ifndef mcvReaderErrors_h
#define mcvReaderErrors_h

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkNew.h"
#include "vtkObject.h"

#include <string>

namespace mcvfilters
{
class ReaderErrors
{
public:
  explicit ReaderErrors(vtkObject* reader)
  {
    this->Callback->SetClientData(&this->Message);
    this->Callback->SetCallback(
      [](vtkObject*, unsigned long, void* client, void* call)
      {
        auto* message = static_cast<std::string*>(client);
        if (message->empty() && call)
        {
          *message = static_cast<const char*>(call);
        }
      });
    reader->AddObserver(vtkCommand::ErrorEvent, this->Callback);
    reader->AddObserver(vtkCommand::WarningEvent, this->Callback);
  }
  // The first message, with VTK's "ERROR: In file, line ... vtkClass (0x...): " prefix removed.
  std::string First() const
  {
    const size_t colon = this->Message.rfind("): ");
    std::string text = colon == std::string::npos ? this->Message : this->Message.substr(colon + 3);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
    {
      text.pop_back();
    }
    return text;
  }
  bool Any() const { return !this->Message.empty(); }

private:
  std::string Message;
  vtkNew<vtkCallbackCommand> Callback;
};
} // namespace mcvfilters

#endif
