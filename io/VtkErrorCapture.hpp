#pragma once
// Internal to cgdem_io (includes VTK; never include it from a public header). VTK reports failures through
// vtkErrorMacro, which prints to the terminal and lets the caller carry on; with an ErrorEvent observer on
// the object, VTK hands the message to the observer instead of printing it (vtkOutputWindow.cxx,
// vtkOutputWindowDisplayErrorText). We keep the last message so it can go into our own exception.
#include <string>

#include <vtkCommand.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

namespace cgdem::io {

class VtkErrorCapture : public vtkCommand {
public:
    static VtkErrorCapture* New() { return new VtkErrorCapture; }

    // Attaches a new capture to `object`; the object keeps it alive.
    static vtkSmartPointer<VtkErrorCapture> attachTo(vtkObject* object) {
        auto capture = vtkSmartPointer<VtkErrorCapture>::New();
        object->AddObserver(vtkCommand::ErrorEvent, capture);
        return capture;
    }

    void Execute(vtkObject*, unsigned long, void* callData) override {
        if (callData == nullptr) return;
        std::string text = static_cast<const char*>(callData);
        // VTK prefixes "ERROR: In <source file>, line N\n<Class> (<address>): "; keep only the message.
        if (const auto classEnd = text.find("): "); classEnd != std::string::npos) text.erase(0, classEnd + 3);
        while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
        message_ = text;
    }

    bool hasError() const { return !message_.empty(); }
    const std::string& message() const { return message_; }

private:
    std::string message_;
};

} // namespace cgdem::io
