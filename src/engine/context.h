// Headless Vulkan context: instance, one physical device, one logical device
// with a compute queue, and a command pool. No window system is touched.
//
// Device choice, in order: ContextOptions::device_name, else the environment
// variable ELLITRACK_DEVICE (a case-insensitive substring of the device name),
// else the first discrete GPU, else the first integrated GPU, else any device
// (Mesa's lavapipe, "llvmpipe", on CPU-only machines).
//
// Validation: ContextOptions::validation, or ELLITRACK_VALIDATION=1, enables
// VK_LAYER_KHRONOS_validation and a debug messenger that records every
// warning and error message; tests assert that none were recorded.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace ellitrack::engine {

struct ContextOptions {
  std::string device_name;  // substring; empty: use ELLITRACK_DEVICE or the default order
  bool validation = false;  // also enabled by ELLITRACK_VALIDATION=1
};

class VulkanContext {
 public:
  explicit VulkanContext(const ContextOptions& options = {});
  ~VulkanContext();
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;

  VkDevice device() const { return device_; }
  VkPhysicalDevice physical_device() const { return physical_device_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_properties_; }
  std::string device_name() const { return properties_.deviceName; }
  // Invocations per subgroup (VkPhysicalDeviceSubgroupProperties::subgroupSize).
  std::uint32_t subgroup_size() const { return subgroup_size_; }
  bool is_cpu_device() const { return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }

  // Size of the largest device-local heap, bytes.
  std::uint64_t device_local_heap_bytes() const;
  // Index of a memory type with all of `flags` among `type_bits`; throws if none.
  std::uint32_t FindMemoryType(std::uint32_t type_bits, VkMemoryPropertyFlags flags) const;

  // Records commands with `record`, submits them to the compute queue and
  // waits for completion. Not thread-safe: one submission at a time.
  void Submit(const std::function<void(VkCommandBuffer)>& record);

  // Validation messages (warnings and errors) recorded since creation or the
  // last TakeValidationMessages().
  std::vector<std::string> TakeValidationMessages();
  std::size_t validation_message_count() const;

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL DebugCallback(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
  void CreateInstance(bool validation);
  void PickPhysicalDevice(const std::string& wanted);
  void CreateDevice();
  void Destroy();  // releases every handle; safe on a partly built context

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_properties_{};
  std::uint32_t subgroup_size_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkCommandBuffer command_buffer_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;

  mutable std::mutex messages_mutex_;
  std::vector<std::string> messages_;
};

}  // namespace ellitrack::engine
